#pragma once
/// The one exception type of superdem. It carries where the problem is: a JSON path into the
/// input (`/cases/3/mu`), a file name, or a command-line option, so that the command can print
/// one line naming what is wrong and exit non-zero.
#include <stdexcept>
#include <string>

namespace superdem {

class Error : public std::runtime_error {
 public:
  Error(std::string where, const std::string& what)
      : std::runtime_error(where.empty() ? what : where + ": " + what), where_(std::move(where)) {}
  const std::string& where() const { return where_; }

 private:
  std::string where_;
};

}  // namespace superdem
