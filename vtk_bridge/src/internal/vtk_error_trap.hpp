#pragma once
// VTK reports trouble as ErrorEvents and WarningEvents, not exceptions: a failed read or
// render otherwise looks like success. A trap keeps the first message of the objects it
// watches, as the one line a user should see.
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkObject.h>
#include <vtkSmartPointer.h>

#include <cstdio>
#include <regex>
#include <string>

namespace bsr::vtk::detail {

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
  std::string line() const {
    std::string line = message_;
    while (!line.empty() && (line.back() == '\n' || line.back() == ' ')) line.pop_back();
    if (const auto p = line.rfind('\n'); p != std::string::npos) line = line.substr(p + 1);
    static const std::regex object_prefix("^vtk\\w+ \\(0x[0-9a-fA-F]+\\): ");
    return std::regex_replace(line, object_prefix, "");
  }

 private:
  bool echo_ = false;
  std::string message_;
  vtkSmartPointer<vtkCallbackCommand> command_ = vtkSmartPointer<vtkCallbackCommand>::New();
};

}  // namespace bsr::vtk::detail
