#pragma once
// Errors the core raises. Every message is one line a user can act on:
// it names the file (and record/line where there is one) and the problem.
#include <stdexcept>
#include <string>

namespace cmd {

class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Bad input data: a file that is malformed, truncated, of another version...
class InputError : public Error {
public:
    using Error::Error;
};

// A bad option or option value given by the user.
class OptionError : public Error {
public:
    using Error::Error;
};

// A plugin could not be found, loaded, or threw while working.
class PluginError : public Error {
public:
    using Error::Error;
};

}  // namespace cmd
