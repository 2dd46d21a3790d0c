// Outputs are checked before a command's work ("outputs checked before work"): every output
// of a command follows io::checkOutputFile's rule, and no two outputs name one file.
#include <sys/stat.h>

#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "commands.h"
#include "ezlift/io/input_error.h"

namespace ezlift::cli {

namespace fs = std::filesystem;

void requireDistinctOutputs(const std::vector<NamedOutput>& outputs) {
  std::vector<fs::path> resolved;
  for (const auto& o : outputs) {
    std::error_code ec;
    fs::path p = fs::weakly_canonical(fs::absolute(o.path, ec), ec);
    if (ec) p = fs::absolute(o.path).lexically_normal();
    resolved.push_back(p);
  }
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    // A character device (/dev/null) may take several outputs: nothing is replaced there.
    struct stat st {};
    if (::stat(outputs[i].path.c_str(), &st) == 0 && S_ISCHR(st.st_mode)) continue;
    for (std::size_t j = 0; j < i; ++j) {
      if (resolved[i] == resolved[j]) {
        throw InputError(outputs[i].path, outputs[i].field,
                         "the same file as " + outputs[j].field + " " + outputs[j].path + ": one would overwrite the other");
      }
    }
  }
}

void requireOutputsAreNotInputs(const std::vector<NamedOutput>& outputs, const std::vector<NamedOutput>& inputs) {
  for (const auto& out : outputs) {
    struct stat os {};
    if (::stat(out.path.c_str(), &os) != 0 || !S_ISREG(os.st_mode)) continue;  // new, a device or a FIFO
    for (const auto& in : inputs) {
      struct stat is {};
      if (::stat(in.path.c_str(), &is) == 0 && is.st_dev == os.st_dev && is.st_ino == os.st_ino) {
        throw InputError(out.path, out.field, "the same file as the input " + in.field + " " + in.path +
                                                  ": it would be overwritten");
      }
    }
  }
}

}  // namespace ezlift::cli
