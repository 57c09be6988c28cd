#include "core/internal/text_file.h"

#include <fstream>
#include <sstream>

#include "core/input_error.h"
#include "core/input_file.h"

namespace ihm::internal {

std::string ReadTextFile(const std::filesystem::path& file, const std::string& what) {
  RequireRegularFile(file, what);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "", "cannot open " + what + " file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void WriteTextFile(const std::filesystem::path& file, const std::string& text) {
  const std::filesystem::path temporary = file.string() + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(file.string(), "", "cannot write file");
    out << text;
    out.flush();
    if (!out) throw InputError(file.string(), "", "write failed");
  }
  std::error_code ec;
  std::filesystem::rename(temporary, file, ec);
  if (ec) throw InputError(file.string(), "", "cannot replace file: " + ec.message());
}

}  // namespace ihm::internal
