#include "render/video_writer.h"

#include <string>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include "core/input_error.h"
#include "render/render_error.h"

namespace ihm::render {
namespace {

std::string AvError(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

}  // namespace

struct VideoWriter::Impl {
  std::string file;
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* convert = nullptr;
  bool header_written = false;

  ~Impl() {
    sws_freeContext(convert);
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&codec);
    if (format != nullptr) {
      if (format->pb != nullptr) avio_closep(&format->pb);
      avformat_free_context(format);
    }
  }

  // Sends `f` (nullptr: flush) and writes every packet the encoder has ready.
  void Encode(const AVFrame* f) {
    int rc = avcodec_send_frame(codec, f);
    if (rc < 0) throw RenderError("H.264 encoder refused a frame: " + AvError(rc));
    while ((rc = avcodec_receive_packet(codec, packet)) >= 0) {
      // Every frame lasts one tick: without a duration the MP4's edit list drops the last frame.
      packet->duration = 1;
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      rc = av_interleaved_write_frame(format, packet);
      if (rc < 0) throw InputError(file, "", "cannot write video: " + AvError(rc));
    }
    if (rc != AVERROR(EAGAIN) && rc != AVERROR_EOF)
      throw RenderError("H.264 encoder failed: " + AvError(rc));
  }
};

VideoWriter::VideoWriter(const std::filesystem::path& file, int width, int height, int fps)
    : impl_(std::make_unique<Impl>()) {
  Impl& v = *impl_;
  v.file = file.string();
  av_log_set_level(
      AV_LOG_ERROR);  // libx264 prints its settings and statistics at the default level
  if (width % 2 != 0 || height % 2 != 0) {
    throw InputError(v.file, "--size",
                     "H.264 needs an even width and height, got " + std::to_string(width) + "x" +
                         std::to_string(height));
  }
  int rc = avformat_alloc_output_context2(&v.format, nullptr, "mp4", v.file.c_str());
  if (rc < 0 || v.format == nullptr)
    throw RenderError("this FFmpeg cannot write MP4: " + AvError(rc));
  const AVCodec* h264 = avcodec_find_encoder_by_name("libx264");
  if (h264 == nullptr) h264 = avcodec_find_encoder(AV_CODEC_ID_H264);
  if (h264 == nullptr)
    throw RenderError("this FFmpeg has no H.264 encoder (Debian: libavcodec59 with libx264)");
  v.stream = avformat_new_stream(v.format, nullptr);
  v.codec = avcodec_alloc_context3(h264);
  v.codec->width = width;
  v.codec->height = height;
  v.codec->time_base = AVRational{1, fps};
  v.codec->framerate = AVRational{fps, 1};
  v.codec->pix_fmt = AV_PIX_FMT_YUV420P;
  v.codec->gop_size = 2 * fps;
  v.codec->thread_count = 0;  // the encoder's choice: all cores
  if (v.format->oformat->flags & AVFMT_GLOBALHEADER) v.codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  // Fast presets: encoding must keep up with llvmpipe on two cores; crf 20 keeps text sharp.
  av_opt_set(v.codec->priv_data, "preset", "veryfast", 0);
  av_opt_set(v.codec->priv_data, "crf", "20", 0);
  rc = avcodec_open2(v.codec, h264, nullptr);
  if (rc < 0) throw RenderError("cannot open the H.264 encoder: " + AvError(rc));
  avcodec_parameters_from_context(v.stream->codecpar, v.codec);
  v.stream->time_base = v.codec->time_base;
  rc = avio_open(&v.format->pb, v.file.c_str(), AVIO_FLAG_WRITE);
  if (rc < 0) throw InputError(v.file, "", "cannot write video: " + AvError(rc));
  rc = avformat_write_header(v.format, nullptr);
  if (rc < 0) throw InputError(v.file, "", "cannot write video header: " + AvError(rc));
  v.header_written = true;
  v.frame = av_frame_alloc();
  v.frame->format = v.codec->pix_fmt;
  v.frame->width = width;
  v.frame->height = height;
  av_frame_get_buffer(v.frame, 0);
  v.packet = av_packet_alloc();
  v.convert = sws_getContext(width, height, AV_PIX_FMT_RGB24, width, height, AV_PIX_FMT_YUV420P,
                             SWS_BILINEAR, nullptr, nullptr, nullptr);
}

VideoWriter::~VideoWriter() {
  if (!finished_ && impl_ && impl_->header_written) {
    try {
      Finish();
    } catch (...) {
      // A destructor must not throw; the file stays as far as it got.
    }
  }
}

void VideoWriter::AddFrame(const RgbImage& image) {
  Impl& v = *impl_;
  if (image.width != v.codec->width || image.height != v.codec->height) {
    throw RenderError("video frame of " + std::to_string(image.width) + "x" +
                      std::to_string(image.height) + " in a video of " +
                      std::to_string(v.codec->width) + "x" + std::to_string(v.codec->height));
  }
  av_frame_make_writable(v.frame);
  const std::uint8_t* source[1] = {image.rgb.data()};
  const int stride[1] = {3 * image.width};
  sws_scale(v.convert, source, stride, 0, image.height, v.frame->data, v.frame->linesize);
  v.frame->pts = frames_++;
  v.Encode(v.frame);
}

void VideoWriter::Finish() {
  if (finished_) return;
  finished_ = true;
  impl_->Encode(nullptr);
  const int rc = av_write_trailer(impl_->format);
  if (rc < 0) throw InputError(impl_->file, "", "cannot finish video: " + AvError(rc));
}

VideoInfo ProbeVideo(const std::filesystem::path& file) {
  const std::string name = file.string();
  AVFormatContext* format = nullptr;
  int rc = avformat_open_input(&format, name.c_str(), nullptr, nullptr);
  if (rc < 0) throw InputError(name, "", "cannot open video: " + AvError(rc));
  struct Cleanup {
    AVFormatContext** format;
    AVCodecContext* codec = nullptr;
    AVFrame* frame = nullptr;
    AVPacket* packet = nullptr;
    ~Cleanup() {
      av_packet_free(&packet);
      av_frame_free(&frame);
      avcodec_free_context(&codec);
      avformat_close_input(format);
    }
  } cleanup{&format};
  if ((rc = avformat_find_stream_info(format, nullptr)) < 0)
    throw InputError(name, "", "cannot read video: " + AvError(rc));
  const int index = av_find_best_stream(format, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (index < 0) throw InputError(name, "", "holds no video stream");
  const AVStream* stream = format->streams[index];
  const AVCodec* decoder = avcodec_find_decoder(stream->codecpar->codec_id);
  if (decoder == nullptr) throw InputError(name, "", "no decoder for its video codec");
  cleanup.codec = avcodec_alloc_context3(decoder);
  avcodec_parameters_to_context(cleanup.codec, stream->codecpar);
  if ((rc = avcodec_open2(cleanup.codec, decoder, nullptr)) < 0)
    throw InputError(name, "", "cannot decode: " + AvError(rc));
  cleanup.frame = av_frame_alloc();
  cleanup.packet = av_packet_alloc();
  VideoInfo info;
  info.width = stream->codecpar->width;
  info.height = stream->codecpar->height;
  info.fps = av_q2d(stream->avg_frame_rate);
  info.codec = decoder->name;
  auto drain = [&] {
    while (avcodec_receive_frame(cleanup.codec, cleanup.frame) >= 0) ++info.frames;
  };
  while (av_read_frame(format, cleanup.packet) >= 0) {
    if (cleanup.packet->stream_index == index) {
      while (avcodec_send_packet(cleanup.codec, cleanup.packet) == AVERROR(EAGAIN)) drain();
      drain();
    }
    av_packet_unref(cleanup.packet);
  }
  avcodec_send_packet(cleanup.codec, nullptr);
  drain();
  return info;
}

}  // namespace ihm::render
