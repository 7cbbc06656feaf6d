#pragma once
// The one error type of Kinema. Loaders and jobs throw it; the command line and
// the editor catch it at their edge and show "kinema: error: <what()>".
//
//   file     the file (or input) the problem is in
//   place    where in it ("line 12", "bones[3].rest_T", "accessor 7"); may be empty
//   problem  what is wrong, in words a user can act on
#include <stdexcept>
#include <string>

namespace kinema {

class Error : public std::runtime_error {
 public:
  Error(std::string file, std::string place, std::string problem);

  const std::string& file() const { return file_; }
  const std::string& place() const { return place_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_, place_, problem_;
};

}  // namespace kinema
