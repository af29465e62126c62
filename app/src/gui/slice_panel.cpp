#include "slice_panel.hpp"

#include <QImage>
#include <QMouseEvent>
#include <QPainter>
#include <QPixmap>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "bsr/error.hpp"
#include "bsr_vtk/plane_slice.hpp"

namespace bsr::gui {

namespace {

constexpr int kSliceSide = 384;
const QColor kCrosshair(90, 200, 255, 220);
const QColor kLetters(255, 170, 60);

}  // namespace

SlicePanel::SlicePanel(app::SceneModel& model, std::optional<app::SliceAxis> axis, QWidget* parent)
    : QLabel(parent), model_(model), axis_(axis) {
  setAlignment(Qt::AlignCenter);
  setMinimumSize(160, 160);
  // The pixmap is scaled to the label, so the label must not size itself by the pixmap: that
  // loop re-lays the window out and resizes the views (a new view for BSR).
  setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Ignored);
  setMouseTracking(true);  // the readout follows the pointer without a button held
  setObjectName(axis ? QString("slice_") + app::to_string(*axis) : QString("slice_plane"));
  listener_ = model_.subscribe([this](const app::Change& c) { on_model_changed(c); });
  update_slice();
}

SlicePanel::~SlicePanel() { model_.unsubscribe(listener_); }

app::PlaneRect SlicePanel::wanted_rect() const {
  return axis_ ? app::ortho_slice(model_.volume(), *axis_, model_.crosshair()) : model_.plane();
}

void SlicePanel::on_model_changed(const app::Change& c) {
  const bool content = c.has(app::kSubstancesChanged) || c.has(app::kWindowLevelChanged) ||
                       c.has(app::kSliceFillChanged);
  const bool moved = !(wanted_rect() == rect_);
  if (content || moved) {
    update_slice();
  } else if (c.has(app::kCrosshairChanged) || c.has(app::kMeasurementsChanged)) {
    show_slice();  // the same image, the overlay changed
  }
}

void SlicePanel::update_slice() {
  // A hidden panel (an orthogonal slice in the comparison layout) makes nothing until shown,
  // its first image included.
  if (!isVisible()) {
    stale_ = true;
    return;
  }
  stale_ = false;
  const app::PlaneRect r = wanted_rect();
  // The window/level as the slice's grey mapping: level - window / 2 black, + window / 2 white.
  const app::WindowLevel& wl = model_.window_level();
  IntensityNormalisation grey;
  grey.min = static_cast<float>(wl.level - 0.5 * wl.window);
  grey.scale = static_cast<float>(1.0 / wl.window);
  try {
    slice_ = vtk::plane_slice(model_.volume(), grey, model_.substances(), r.origin, r.point1,
                              r.point2, kSliceSide, model_.slice_fill());
  } catch (const Error& e) {
    emit failed(e.what());
    return;
  }
  rect_ = r;
  letters_ = app::edge_letters(rect_);
  show_slice();
}

QRect SlicePanel::image_rect() const {
  if (slice_.width == 0) return {};
  QSize s(slice_.width, slice_.height);
  s.scale(size(), Qt::KeepAspectRatio);
  return {QPoint((width() - s.width()) / 2, (height() - s.height()) / 2), s};
}

std::optional<glm::dvec3> SlicePanel::world_at(const QPoint& position) const {
  const QRect r = image_rect();
  if (r.isEmpty() || !r.contains(position)) return std::nullopt;
  const double s = (position.x() - r.left() + 0.5) / r.width();
  const double t = 1.0 - (position.y() - r.top() + 0.5) / r.height();
  return app::rect_point(rect_, s, t);
}

QPoint SlicePanel::position_of(const glm::dvec3& world) const {
  const QRect r = image_rect();
  const glm::dvec3 c = app::rect_coordinates(rect_, world);
  return {r.left() + static_cast<int>(std::floor(c.x * r.width())),
          r.top() + static_cast<int>(std::floor((1.0 - c.y) * r.height()))};
}

QString SlicePanel::describe(const QPoint& position) const {
  const std::optional<glm::dvec3> w = world_at(position);
  if (!w) return {};
  const Volume& v = model_.volume();
  const glm::dvec3 ijk = v.world_to_index(*w);
  std::int64_t n[3];
  for (int a = 0; a < 3; ++a) {
    n[a] = static_cast<std::int64_t>(std::floor(ijk[a] + 0.5));
    if (n[a] < 0 || n[a] >= v.dims[a]) return "outside the volume";
  }
  const auto voxel = static_cast<std::size_t>(n[0] + v.dims[0] * (n[1] + v.dims[1] * n[2]));
  const std::uint16_t label = v.labels.empty() ? 0 : v.labels[voxel];
  std::string name = "background";
  for (const Substance& s : model_.substances()) {
    if (s.label == label && label != 0) name = s.name;
  }
  char where[160];
  std::snprintf(where, sizeof where,
                " (label %u)  voxel %lld %lld %lld  at %.1f, %.1f, %.1f mm (LPS)",
                static_cast<unsigned>(label), static_cast<long long>(n[0]),
                static_cast<long long>(n[1]), static_cast<long long>(n[2]), w->x, w->y, w->z);
  QString text = QString::fromStdString(name + where);
  if (v.has_intensity()) {
    text += QString("  intensity %1").arg(static_cast<double>(v.intensity[voxel]), 0, 'g', 6);
  }
  return text;
}

void SlicePanel::show_slice() {
  if (slice_.width == 0) return;
  const QImage image(slice_.rgba.data(), slice_.width, slice_.height, slice_.width * 4,
                     QImage::Format_RGBA8888);
  QPixmap shown = QPixmap::fromImage(image.copy())
                      .scaled(size(), Qt::KeepAspectRatio, Qt::SmoothTransformation);
  const int w = shown.width();
  const int h = shown.height();
  QPainter paint(&shown);
  // The crosshair: on an orthogonal slice it always lies in the slice; on the plane, where it
  // is within half a voxel of it.
  const Volume& v = model_.volume();
  const double half_voxel = 0.5 * std::min({v.spacing.x, v.spacing.y, v.spacing.z});
  const glm::dvec3 c = app::rect_coordinates(rect_, model_.crosshair());
  if ((axis_ || std::abs(c.z) <= half_voxel) && c.x >= 0.0 && c.x <= 1.0 && c.y >= 0.0 &&
      c.y <= 1.0) {
    paint.setPen(QPen(kCrosshair, 1));
    const int x = static_cast<int>(std::floor(c.x * w));
    const int y = static_cast<int>(std::floor((1.0 - c.y) * h));
    paint.drawLine(x, 0, x, h - 1);
    paint.drawLine(0, y, w - 1, y);
  }
  draw_measurements(paint, w, h);
  // The patient-side letters at the edges' middles.
  QFont bold = paint.font();
  bold.setBold(true);
  paint.setFont(bold);
  paint.setPen(kLetters);
  const int m = 4;
  paint.drawText(QRect(m, 0, w - 2 * m, h), Qt::AlignLeft | Qt::AlignVCenter,
                 QString::fromStdString(letters_.left));
  paint.drawText(QRect(m, 0, w - 2 * m, h), Qt::AlignRight | Qt::AlignVCenter,
                 QString::fromStdString(letters_.right));
  paint.drawText(QRect(0, m, w, h - 2 * m), Qt::AlignHCenter | Qt::AlignTop,
                 QString::fromStdString(letters_.top));
  paint.drawText(QRect(0, m, w, h - 2 * m), Qt::AlignHCenter | Qt::AlignBottom,
                 QString::fromStdString(letters_.bottom));
  // A scale bar, at most a third of the width, bottom right.
  const double mm_per_pixel = glm::length(rect_.point1 - rect_.origin) / std::max(1, w);
  if (const std::optional<double> bar = app::scale_bar_mm(w * mm_per_pixel / 3.0)) {
    const int px = static_cast<int>(std::lround(*bar / mm_per_pixel));
    const int x1 = w - 3 * m;
    const int y = h - 3 * m;
    paint.setPen(QPen(Qt::white, 2));
    paint.drawLine(x1 - px, y, x1, y);
    paint.drawLine(x1 - px, y - 3, x1 - px, y + 3);
    paint.drawLine(x1, y - 3, x1, y + 3);
    paint.drawText(QRect(x1 - px - 40, y - 22, px + 40, 18), Qt::AlignRight | Qt::AlignBottom,
                   QString("%1 mm").arg(*bar, 0, 'g', 3));
  }
  if (v.has_intensity()) {
    // Top left, a line lower where the top edge's letter would be under it.
    const app::WindowLevel& wl = model_.window_level();
    const QString text = QString("W %1  L %2").arg(wl.window, 0, 'g', 4).arg(wl.level, 0, 'g', 4);
    const QFontMetrics metrics(paint.font());
    const int letter_left =
        (w - metrics.horizontalAdvance(QString::fromStdString(letters_.top))) / 2;
    const int y = 6 + metrics.horizontalAdvance(text) + 6 > letter_left ? 6 + metrics.height() : 4;
    paint.setPen(Qt::yellow);
    paint.drawText(QRect(6, y, w - 12, metrics.height()), Qt::AlignLeft | Qt::AlignTop, text);
  }
  paint.end();
  setPixmap(shown);
}

double SlicePanel::on_slice_mm() const {
  const Volume& v = model_.volume();
  const double half_voxel = 0.5 * std::min({v.spacing.x, v.spacing.y, v.spacing.z});
  return axis_ ? std::max(half_voxel, 0.5 * app::slice_step_mm(v, *axis_)) : half_voxel;
}

void SlicePanel::draw_measurements(QPainter& paint, int w, int h) const {
  const double near = on_slice_mm();
  // Image pixels of a world point, and whether it lies on this slice.
  const auto place = [&](const glm::dvec3& p, QPointF* at) {
    const glm::dvec3 c = app::rect_coordinates(rect_, p);
    *at = QPointF(c.x * w, (1.0 - c.y) * h);
    return std::abs(c.z) <= near;
  };
  const QColor ruler_colour(240, 240, 60);
  const auto draw_ruler = [&](const glm::dvec3& a, const glm::dvec3& b) {
    QPointF pa, pb;
    if (!place(a, &pa) || !place(b, &pb)) return;
    paint.setPen(QPen(ruler_colour, 2));
    paint.drawLine(pa, pb);
    paint.drawEllipse(pa, 2.5, 2.5);
    paint.drawEllipse(pb, 2.5, 2.5);
    paint.drawText(0.5 * (pa + pb) + QPointF(6, -6),
                   QString("%1 mm").arg(glm::length(b - a), 0, 'f', 1));
  };
  for (const app::Ruler& r : model_.rulers()) draw_ruler(r.a, r.b);
  if (ruler_from_ && glm::length(ruler_to_ - *ruler_from_) > 0.0)
    draw_ruler(*ruler_from_, ruler_to_);
  paint.setPen(QPen(QColor(255, 90, 220), 2));
  for (const app::Fiducial& f : model_.fiducials()) {
    QPointF at;
    if (!place(f.at, &at)) continue;
    paint.drawLine(at - QPointF(5, 0), at + QPointF(5, 0));
    paint.drawLine(at - QPointF(0, 5), at + QPointF(0, 5));
    paint.drawText(at + QPointF(6, -6), QString::fromStdString(f.name));
  }
}

void SlicePanel::move_crosshair(const QPoint& position) {
  if (const std::optional<glm::dvec3> w = world_at(position)) model_.set_crosshair(*w);
}

void SlicePanel::step(int n) {
  if (!axis_ || n == 0) return;
  const double d = app::slice_step_mm(model_.volume(), *axis_);
  model_.set_crosshair(model_.crosshair() + static_cast<double>(n) * d * app::slice_normal(*axis_));
}

void SlicePanel::mousePressEvent(QMouseEvent* event) {
  if (event->button() == Qt::LeftButton) {
    const std::optional<glm::dvec3> at = world_at(event->pos());
    switch (model_.pointer_mode()) {
      case app::PointerMode::Ruler:
        ruler_from_ = at;  // none off the image
        if (at) ruler_to_ = *at;
        break;
      case app::PointerMode::Fiducial:
        if (at) model_.add_fiducial(*at);
        break;
      case app::PointerMode::Crosshair:
        pointing_ = true;
        move_crosshair(event->pos());
        break;
    }
    event->accept();
    return;
  }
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
  emit pointed(describe(event->pos()));
  if (ruler_from_) {
    if (const std::optional<glm::dvec3> at = world_at(event->pos())) {
      ruler_to_ = *at;
      show_slice();
    }
    event->accept();
    return;
  }
  if (pointing_) {
    move_crosshair(event->pos());
    event->accept();
    return;
  }
  if (!adjusting_) {
    QLabel::mouseMoveEvent(event);
    return;
  }
  // A drag across the panel's width spans the intensities' full range: right widens the
  // window, down raises the level (darker), as 3D Slicer's slice views do.
  const double range = model_.full_range().window;
  const double per_pixel = range / std::max(1, width());
  const QPoint d = event->pos() - drag_from_;
  app::WindowLevel wl = drag_start_;
  wl.window = std::max(range * 1e-4, drag_start_.window + d.x() * per_pixel);
  wl.level = drag_start_.level + d.y() * per_pixel;
  model_.set_window_level(wl);
  event->accept();
}

void SlicePanel::mouseReleaseEvent(QMouseEvent* event) {
  if (event->button() == Qt::LeftButton && ruler_from_) {
    const glm::dvec3 from = *ruler_from_;
    ruler_from_.reset();
    if (const std::optional<glm::dvec3> at = world_at(event->pos())) ruler_to_ = *at;
    if (glm::length(ruler_to_ - from) > 0.0) {
      model_.add_ruler({from, ruler_to_});  // shows it
    } else {
      show_slice();
    }
    event->accept();
    return;
  }
  if (event->button() == Qt::LeftButton && pointing_) {
    pointing_ = false;
    event->accept();
    return;
  }
  if (!adjusting_ || event->button() != Qt::RightButton) {
    QLabel::mouseReleaseEvent(event);
    return;
  }
  adjusting_ = false;
  event->accept();
}

void SlicePanel::wheelEvent(QWheelEvent* event) {
  if (!axis_) {
    QLabel::wheelEvent(event);
    return;
  }
  const int dy = event->angleDelta().y();
  if (dy == 0) return;           // a sideways scroll
  const int notches = dy / 120;  // a touchpad's smaller deltas still step once
  step(notches != 0 ? notches : (dy > 0 ? 1 : -1));
  event->accept();
}

void SlicePanel::showEvent(QShowEvent* event) {
  QLabel::showEvent(event);
  if (stale_) update_slice();
}

void SlicePanel::resizeEvent(QResizeEvent* event) {
  QLabel::resizeEvent(event);
  show_slice();
}

}  // namespace bsr::gui
