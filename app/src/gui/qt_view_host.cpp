#include "qt_view_host.hpp"

#include <QFutureWatcher>
#include <QTimer>
#include <QtConcurrent/QtConcurrent>

namespace bsr::gui {

QtViewHost::QtViewHost(QObject* parent, std::function<void(const std::string&, int)> message,
                       std::function<void()> status_changed, std::function<bool()> shown)
    : QObject(parent),
      message_(std::move(message)),
      status_changed_(std::move(status_changed)),
      shown_(std::move(shown)) {
  idle_ = new QTimer(this);
  idle_->setSingleShot(true);
  connect(idle_, &QTimer::timeout, this, [this] {
    if (idle_fire_) idle_fire_();
  });
}

void QtViewHost::post(std::function<void()> task) { QTimer::singleShot(0, this, std::move(task)); }

void QtViewHost::start_idle_timer(int ms, std::function<void()> fire) {
  idle_fire_ = std::move(fire);
  idle_->start(ms);
}

void QtViewHost::stop_idle_timer() { idle_->stop(); }

void QtViewHost::run_on_worker(std::function<std::function<void()>()> work) {
  using Watcher = QFutureWatcher<std::function<void()>>;
  // Parented to the host: a build that lands after the window closed runs nothing.
  auto* watcher = new Watcher(this);
  connect(watcher, &Watcher::finished, this, [watcher] {
    const std::function<void()> then = watcher->result();
    watcher->deleteLater();
    if (then) then();
  });
  watcher->setFuture(QtConcurrent::run(std::move(work)));
}

}  // namespace bsr::gui
