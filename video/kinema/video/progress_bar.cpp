#include "kinema/video/progress_bar.h"

#include <string>

namespace kinema::video {

void progress_bar(std::ostream& out, int done, int total) {
  constexpr int kWidth = 30;
  const int filled = total > 0 ? static_cast<int>(static_cast<long long>(kWidth) * done / total) : kWidth;
  out << "\r[" << std::string(filled, '#') << std::string(kWidth - filled, '.') << "] " << done << "/" << total
      << " frames" << (done >= total ? "\n" : "") << std::flush;
}

}  // namespace kinema::video
