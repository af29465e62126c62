#pragma once
// VTK reports trouble as ErrorEvents and WarningEvents, not exceptions: a failed read or
// render otherwise looks like success. A trap keeps the first message of the objects it
// watches, as the one line a user should see.
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkObject.h>
#include <vtkSmartPointer.h>

#include <regex>
#include <string>

namespace bsr::vtk::detail {

class VtkErrorTrap {
 public:
  VtkErrorTrap() {
    command_->SetClientData(&message_);
    command_->SetCallback([](vtkObject*, unsigned long, void* client, void* call) {
      auto* m = static_cast<std::string*>(client);
      if (m->empty()) m->assign(call ? static_cast<const char*>(call) : "VTK reported an error");
    });
  }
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
  std::string message_;
  vtkSmartPointer<vtkCallbackCommand> command_ = vtkSmartPointer<vtkCallbackCommand>::New();
};

}  // namespace bsr::vtk::detail
