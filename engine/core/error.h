#pragma once
// Errors shared by every engine module.
//
// InputError is a broken precondition on data that came from outside (a file,
// a flag): it names the file and the field or line that is wrong, so the CLI
// can print it as one line and exit 2, and the GUI can show it and go on.

#include <stdexcept>
#include <string>

namespace mt {

class InputError : public std::runtime_error {
 public:
  // file: the file (or flag) at fault; where: the field path or "line N"
  // inside it (may be empty); what: what is wrong.
  InputError(std::string file, std::string where, const std::string& what);

  const std::string& file() const { return file_; }
  const std::string& where() const { return where_; }

 private:
  std::string file_;
  std::string where_;
};

}  // namespace mt
