#pragma once
// The view set's host in the Qt window: posted tasks and the idle timer on Qt's event loop,
// builds on Qt's thread pool, messages and status updates to the window.
#include <QObject>

#include <functional>
#include <string>

#include "render/view_set.hpp"

class QTimer;

namespace bsr::gui {

class QtViewHost : public QObject, public app::ViewHost {
  Q_OBJECT

 public:
  // `message` and `status_changed` go to the window; `shown` says whether it is on screen.
  QtViewHost(QObject* parent, std::function<void(const std::string&, int)> message,
             std::function<void()> status_changed, std::function<bool()> shown);

  void post(std::function<void()> task) override;
  void start_idle_timer(int ms, std::function<void()> fire) override;
  void stop_idle_timer() override;
  void run_on_worker(std::function<std::function<void()>()> work) override;
  void message(const std::string& text, int timeout_ms) override { message_(text, timeout_ms); }
  void status_changed() override { status_changed_(); }
  bool shown() const override { return shown_(); }

 private:
  std::function<void(const std::string&, int)> message_;
  std::function<void()> status_changed_;
  std::function<bool()> shown_;
  QTimer* idle_ = nullptr;
  std::function<void()> idle_fire_;
};

}  // namespace bsr::gui
