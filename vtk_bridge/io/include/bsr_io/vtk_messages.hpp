#pragma once
// VTK reports trouble as ErrorEvents and WarningEvents, not exceptions: a failed read or
// render otherwise looks like success. Two catchers:
// - VtkErrorTrap keeps the first message of the objects it watches, as the one line a user
//   should see.
// - VtkOutputCapture takes, on its thread and while it lives, everything VTK would print
//   through vtkOutputWindow: the executive's 9-11 line blocks, generic warnings such as
//   "Error reading binary data!" that no object's event carries, MetaIO's messages routed
//   there. A reader's failure is then one line; nothing is printed raw.
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkObject.h>
#include <vtkSmartPointer.h>

#include <cstdio>
#include <regex>
#include <string>
#include <vector>

namespace bsr::io {

class VtkErrorTrap {
 public:
  // echo: also write each message to stderr as it comes. For render windows: VTK's X window
  // code reports a failed display or GLX context and then calls abort(), so a message kept
  // for later would die with the process unseen.
  explicit VtkErrorTrap(bool echo = false) : echo_(echo) {
    command_->SetClientData(this);
    command_->SetCallback([](vtkObject*, unsigned long, void* client, void* call) {
      auto* trap = static_cast<VtkErrorTrap*>(client);
      const char* text = call ? static_cast<const char*>(call) : "VTK reported an error";
      if (trap->echo_) {
        std::fputs(text, stderr);
        std::fflush(stderr);
      }
      if (trap->message_.empty()) trap->message_.assign(text);
    });
  }
  // The callback holds this object's address.
  VtkErrorTrap(const VtkErrorTrap&) = delete;
  VtkErrorTrap& operator=(const VtkErrorTrap&) = delete;
  // Errors always; warnings too where VTK uses them for failures (truncated data).
  void watch(vtkObject* object, bool warnings = false) {
    object->AddObserver(vtkCommand::ErrorEvent, command_);
    if (warnings) object->AddObserver(vtkCommand::WarningEvent, command_);
  }
  bool caught() const { return !message_.empty(); }
  void clear() { message_.clear(); }
  // The message's last line (VTK's start with a location line), without the
  // "vtkSomething (0x55...): " prefix, which says nothing to a user.
  std::string line() const { return last_line(message_); }

  static std::string last_line(std::string text) {
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    if (const auto p = text.rfind('\n'); p != std::string::npos) text = text.substr(p + 1);
    static const std::regex object_prefix("^vtk\\w+ \\(0x[0-9a-fA-F]+\\): ");
    return std::regex_replace(text, object_prefix, "");
  }

 private:
  bool echo_ = false;
  std::string message_;
  vtkSmartPointer<vtkCallbackCommand> command_ = vtkSmartPointer<vtkCallbackCommand>::New();
};

// While one lives on a thread, VTK's output-window text from that thread is kept here instead
// of printed. Nests: the innermost capture takes the text. Other threads are unaffected.
class VtkOutputCapture {
 public:
  VtkOutputCapture();
  ~VtkOutputCapture();
  VtkOutputCapture(const VtkOutputCapture&) = delete;
  VtkOutputCapture& operator=(const VtkOutputCapture&) = delete;

  // Errors and warnings (debug and plain text are dropped), in order.
  const std::vector<std::string>& messages() const { return messages_; }
  bool any() const { return !messages_.empty(); }
  // The first message's cause as one line (see VtkErrorTrap::last_line).
  std::string first_line() const;
  void add(const char* text);

 private:
  VtkOutputCapture* outer_;
  std::vector<std::string> messages_;
};

// While one lives, std::cerr is kept here instead of printed: MetaIO, inside VTK's MetaImage
// reader, writes its failures ("Uncompress failed", "not read completely") straight to
// std::cerr and returns as if it had read the data. One at a time, process-wide (std::cerr
// is one stream): a second waits for the first.
class StderrCapture {
 public:
  StderrCapture();
  ~StderrCapture();
  StderrCapture(const StderrCapture&) = delete;
  StderrCapture& operator=(const StderrCapture&) = delete;
  // What was written so far, its first line.
  std::string first_line() const;

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace bsr::io
