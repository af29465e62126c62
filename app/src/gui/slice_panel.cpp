#include "slice_panel.hpp"

#include <QImage>
#include <QMouseEvent>
#include <QPainter>
#include <QPixmap>

#include <algorithm>

#include "bsr/error.hpp"
#include "bsr_vtk/plane_slice.hpp"

namespace bsr::gui {

SlicePanel::SlicePanel(app::SceneModel& model, QWidget* parent) : QLabel(parent), model_(model) {
  setAlignment(Qt::AlignCenter);
  setMinimumSize(256, 256);
  // The pixmap is scaled to the label, so the label must not size itself by the pixmap: that
  // loop re-lays the window out and resizes the views (a new view for BSR).
  setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Ignored);
  listener_ = model_.subscribe([this](const app::Change& c) {
    if (c.has(app::kPlaneChanged) || c.has(app::kSubstancesChanged) ||
        c.has(app::kWindowLevelChanged)) {
      update_slice();
    }
  });
  update_slice();
}

SlicePanel::~SlicePanel() { model_.unsubscribe(listener_); }

void SlicePanel::update_slice() {
  const app::PlaneRect& p = model_.plane();
  // The window/level as the slice's grey mapping: level - window / 2 black, + window / 2 white.
  const app::WindowLevel& wl = model_.window_level();
  IntensityNormalisation grey;
  grey.min = static_cast<float>(wl.level - 0.5 * wl.window);
  grey.scale = static_cast<float>(1.0 / wl.window);
  try {
    slice_ = vtk::plane_slice(model_.volume(), grey, model_.substances(), p.origin, p.point1,
                              p.point2, 384);
  } catch (const Error& e) {
    emit failed(e.what());
    return;
  }
  show_slice();
}

void SlicePanel::show_slice() {
  if (slice_.width == 0) return;
  const QImage image(slice_.rgba.data(), slice_.width, slice_.height, slice_.width * 4,
                     QImage::Format_RGBA8888);
  QPixmap shown = QPixmap::fromImage(image.copy())
                      .scaled(size(), Qt::KeepAspectRatio, Qt::SmoothTransformation);
  if (model_.volume().has_intensity()) {
    const app::WindowLevel& wl = model_.window_level();
    QPainter paint(&shown);
    paint.setPen(Qt::yellow);
    paint.drawText(QRect(6, 4, shown.width() - 12, 20), Qt::AlignLeft | Qt::AlignTop,
                   QString("W %1  L %2").arg(wl.window, 0, 'g', 4).arg(wl.level, 0, 'g', 4));
  }
  setPixmap(shown);
}

void SlicePanel::mousePressEvent(QMouseEvent* event) {
  if (event->button() != Qt::RightButton || !model_.volume().has_intensity()) {
    QLabel::mousePressEvent(event);
    return;
  }
  adjusting_ = true;
  drag_from_ = event->pos();
  drag_start_ = model_.window_level();
  event->accept();
}

void SlicePanel::mouseMoveEvent(QMouseEvent* event) {
  if (!adjusting_) {
    QLabel::mouseMoveEvent(event);
    return;
  }
  // A drag across the panel's width spans the intensities' full range: right widens the
  // window, down raises the level (darker), as 3D Slicer's slice views do.
  const double range = model_.full_range().window;
  const double per_pixel = range / std::max(1, width());
  const QPoint d = event->pos() - drag_from_;
  app::WindowLevel w = drag_start_;
  w.window = std::max(range * 1e-4, drag_start_.window + d.x() * per_pixel);
  w.level = drag_start_.level + d.y() * per_pixel;
  model_.set_window_level(w);
  event->accept();
}

void SlicePanel::mouseReleaseEvent(QMouseEvent* event) {
  if (!adjusting_ || event->button() != Qt::RightButton) {
    QLabel::mouseReleaseEvent(event);
    return;
  }
  adjusting_ = false;
  event->accept();
}

void SlicePanel::resizeEvent(QResizeEvent* event) {
  QLabel::resizeEvent(event);
  show_slice();
}

}  // namespace bsr::gui
