// How an isolated child tells its parent what it does. The child's stdout and stderr are one pipe; its
// messages travel in the same stream, as lines that start with kMessageMarker, so that what a case prints
// and the messages around it arrive in the order they were written (a crash record carries exactly what
// the case printed). Messages:
//   DEVICE {"device": <device report JSON>, "text": <device report text>, "validation": bool}
//   START <case name>
//   END <record JSON, record.h>
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace ser {

inline constexpr std::string_view kMessageMarker = "\x1eser-suite:";

// Child side: flushes stdio (so earlier output comes first), then writes the message line to fd 1.
void sendMessage(std::string_view type, std::string_view payload);

// Parent side: splits the child's byte stream into output text and messages.
class MessageReader {
 public:
  struct Event {
    bool message;         // false: `payload` is output text
    std::string type;     // DEVICE, START, END
    std::string payload;
  };
  void feed(std::string_view bytes);
  // At end of stream: whatever is held back is output.
  void finish();
  std::vector<Event> take();

 private:
  std::string buffer_;
  std::vector<Event> events_;
};

}  // namespace ser
