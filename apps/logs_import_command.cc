#include <cstdio>

#include "apps/commands.h"
#include "core/recording.h"

namespace ihm::apps {

int RunLogsImport(const LogsImportOptions& options) {
  const RecordingImport import = ImportRecording(options.recording, options.out_file);
  std::printf("%s: %d steps at %g Hz from %s\n", options.out_file.c_str(), import.steps,
              import.rate_hz, options.recording.c_str());
  for (const auto& b : import.bodies) {
    std::printf("  %-20s %6d samples, posed in %d of %d steps, longest gap %.3f s\n",
                b.name.c_str(), b.samples, b.steps_posed, import.steps, b.longest_gap_s);
  }
  return 0;
}

}  // namespace ihm::apps
