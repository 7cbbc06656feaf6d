#pragma once
// A progress bar on a terminal stream: "\r[#######.............]  21/60 frames",
// redrawn in place, with a newline once done == total.
#include <ostream>

namespace kinema::video {

void progress_bar(std::ostream& out, int done, int total);

}  // namespace kinema::video
