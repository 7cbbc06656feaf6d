#include "kinema/runtime/error.h"

namespace kinema {

static std::string compose(const std::string& file, const std::string& place,
                           const std::string& problem) {
  std::string message = file.empty() ? std::string("<input>") : file;
  if (!place.empty()) message += ": " + place;
  return message + ": " + problem;
}

Error::Error(std::string file, std::string place, std::string problem)
    : std::runtime_error(compose(file, place, problem)),
      file_(std::move(file)),
      place_(std::move(place)),
      problem_(std::move(problem)) {}

}  // namespace kinema
