#include "core/input_file.h"

#include "core/input_error.h"

namespace ihm {

void RequireRegularFile(const std::filesystem::path& file, const std::string& what,
                        std::uintmax_t max_bytes) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(file, ec);
  if (ec || !std::filesystem::exists(status)) {
    const std::string why =
        ec && ec != std::errc::no_such_file_or_directory ? " (" + ec.message() + ")" : "";
    throw InputError(file.string(), "", "no such " + what + " file" + why);
  }
  if (std::filesystem::is_directory(status))
    throw InputError(file.string(), "", "is a folder, expected a " + what + " file");
  if (!std::filesystem::is_regular_file(status)) {
    throw InputError(file.string(), "",
                     "is not a regular file (a pipe or a device), expected a " + what + " file");
  }
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (!ec && size > max_bytes) {
    throw InputError(file.string(), "",
                     "holds " + std::to_string(size >> 20) + " MiB, more than the " +
                         std::to_string(max_bytes >> 20) + " MiB a " + what + " file may");
  }
}

}  // namespace ihm
