#pragma once
// Helpers of the input checks: the "value or documented error" rule and a
// private scratch file for loaders that take a path.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <typeinfo>

#include "vsgrasp/fuzz_checks/input_checks.hpp"

namespace vsgrasp::fuzz {

// Demangled name of the dynamic type of e.
std::string type_name(const std::exception& e);

// Runs load(). Returns true if it returned, false if it threw Documented (the
// loader refused the input as it says it does); any other exception becomes a
// ContractViolation naming the surface, the exception's type and message.
template <class Documented, class Load>
bool value_or_documented_error(const char* surface, Load&& load) {
  try {
    load();
    return true;
  } catch (const Documented&) {
    return false;
  } catch (const ContractViolation&) {
    throw;
  } catch (const std::exception& e) {
    throw ContractViolation(std::string(surface) + ": " + type_name(e) + " escaped the loader: " + e.what());
  } catch (...) {
    throw ContractViolation(std::string(surface) + ": a non-std exception escaped the loader");
  }
}

// Throws ContractViolation("surface: what") unless ok.
void require(bool ok, const char* surface, const std::string& what);

// Writes the bytes to <private scratch folder>/<stem><extension> (the same
// path for every call of a process; the folder is removed at exit) and
// returns its path.
std::string scratch_file(const std::uint8_t* data, std::size_t size, const std::string& stem,
                         const std::string& extension);
std::string scratch_path(const std::string& file_name);

}  // namespace vsgrasp::fuzz
