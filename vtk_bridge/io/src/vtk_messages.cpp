#include "bsr_io/vtk_messages.hpp"

#include <vtkLogger.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>

#include <iostream>
#include <mutex>
#include <sstream>

namespace bsr::io {

namespace {

thread_local VtkOutputCapture* t_capture = nullptr;

// Installed once as VTK's output window: text from a thread with a capture goes to it, all
// other text to the window that was there before.
class CapturingOutputWindow : public vtkOutputWindow {
 public:
  static CapturingOutputWindow* New();
  vtkTypeMacro(CapturingOutputWindow, vtkOutputWindow)

      void DisplayErrorText(const char* text) override {
    route(text, &vtkOutputWindow::DisplayErrorText);
  }
  void DisplayWarningText(const char* text) override {
    route(text, &vtkOutputWindow::DisplayWarningText);
  }
  void DisplayGenericWarningText(const char* text) override {
    route(text, &vtkOutputWindow::DisplayGenericWarningText);
  }
  void DisplayText(const char* text) override {
    if (t_capture) return;  // plain and debug text during a read: nothing a user needs
    if (previous) previous->DisplayText(text);
  }
  void DisplayDebugText(const char* text) override {
    if (t_capture) return;
    if (previous) previous->DisplayDebugText(text);
  }

  vtkSmartPointer<vtkOutputWindow> previous;

 private:
  void route(const char* text, void (vtkOutputWindow::*show)(const char*)) {
    if (t_capture) {
      t_capture->add(text);
    } else if (previous) {
      (previous.Get()->*show)(text);
    }
  }
};

vtkStandardNewMacro(CapturingOutputWindow);

void install() {
  static std::once_flag once;
  std::call_once(once, [] {
    vtkSmartPointer<vtkOutputWindow> before = vtkOutputWindow::GetInstance();
    auto w = vtkSmartPointer<CapturingOutputWindow>::New();
    w->previous = before;
    // VTK logs every standard-macro message through vtkLogger to stderr before it reaches
    // the output window (vtkOutputWindow.cxx), where no capture can see it: the logger is
    // kept off stderr, and the window before ours prints what no capture takes.
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
    before->SetDisplayModeToAlwaysStdErr();
    vtkOutputWindow::SetInstance(w);
  });
}

}  // namespace

VtkOutputCapture::VtkOutputCapture() : outer_(t_capture) {
  install();
  t_capture = this;
}

VtkOutputCapture::~VtkOutputCapture() { t_capture = outer_; }

void VtkOutputCapture::add(const char* text) { messages_.emplace_back(text ? text : ""); }

std::string VtkOutputCapture::first_line() const {
  return messages_.empty() ? std::string() : VtkErrorTrap::last_line(messages_.front());
}

struct StderrCapture::Impl {
  std::unique_lock<std::mutex> lock;
  std::stringstream text;
  std::streambuf* before = nullptr;
};

namespace {
std::mutex g_stderr_mutex;
}

StderrCapture::StderrCapture() : impl_(new Impl) {
  impl_->lock = std::unique_lock<std::mutex>(g_stderr_mutex);
  impl_->before = std::cerr.rdbuf(impl_->text.rdbuf());
}

StderrCapture::~StderrCapture() {
  std::cerr.rdbuf(impl_->before);
  delete impl_;
}

std::string StderrCapture::first_line() const {
  std::string t = impl_->text.str();
  while (!t.empty() && (t.front() == '\n' || t.front() == ' ')) t.erase(0, 1);
  if (const auto nl = t.find('\n'); nl != std::string::npos) t.resize(nl);
  return t;
}

}  // namespace bsr::io
