#include "runner/child_protocol.h"

#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <utility>

namespace ser {

void sendMessage(std::string_view type, std::string_view payload) {
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  std::string line(kMessageMarker);
  line.append(type).append(" ").append(payload).append("\n");
  for (size_t done = 0; done < line.size();) {
    const ssize_t n = ::write(1, line.data() + done, line.size() - done);
    if (n <= 0) return;  // the parent is gone; the child ends with the pipe
    done += static_cast<size_t>(n);
  }
}

void MessageReader::feed(std::string_view bytes) {
  buffer_.append(bytes);
  size_t pos = 0;
  while (pos < buffer_.size()) {
    const size_t mark = buffer_.find('\x1e', pos);
    const size_t textEnd = mark == std::string::npos ? buffer_.size() : mark;
    if (textEnd > pos) events_.push_back({false, {}, buffer_.substr(pos, textEnd - pos)});
    pos = textEnd;
    if (mark == std::string::npos) break;
    const size_t eol = buffer_.find('\n', mark);
    if (eol == std::string::npos) break;  // the rest of the line is still on its way
    const std::string_view line(buffer_.data() + mark, eol - mark);
    if (line.substr(0, kMessageMarker.size()) == kMessageMarker) {
      const std::string_view body = line.substr(kMessageMarker.size());
      const size_t space = body.find(' ');
      events_.push_back({true, std::string(body.substr(0, space)),
                         space == std::string_view::npos ? std::string() : std::string(body.substr(space + 1))});
      pos = eol + 1;
    } else {
      events_.push_back({false, {}, std::string(1, '\x1e')});  // a stray separator the case printed
      pos = mark + 1;
    }
  }
  buffer_.erase(0, pos);
}

void MessageReader::finish() {
  if (!buffer_.empty()) events_.push_back({false, {}, buffer_});
  buffer_.clear();
}

std::vector<MessageReader::Event> MessageReader::take() { return std::exchange(events_, {}); }

}  // namespace ser
