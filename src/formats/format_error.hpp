#pragma once

#include <stdexcept>

namespace stepaside::formats {

/// A file that cannot be used; what() says where ("file:line[:col]: key: problem") and why.
class FormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace stepaside::formats
