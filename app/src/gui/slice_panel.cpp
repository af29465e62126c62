#include "slice_panel.hpp"

#include <QImage>
#include <QPixmap>

#include "bsr/error.hpp"
#include "bsr_vtk/plane_slice.hpp"

namespace bsr::gui {

SlicePanel::SlicePanel(app::SceneModel& model, QWidget* parent)
    : QLabel(parent), model_(model), normalise_(model.volume().intensity_normalisation()) {
  setAlignment(Qt::AlignCenter);
  setMinimumSize(256, 256);
  // The pixmap is scaled to the label, so the label must not size itself by the pixmap: that
  // loop re-lays the window out and resizes the views (a new view for BSR).
  setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Ignored);
  listener_ = model_.subscribe([this](const app::Change& c) {
    if (c.has(app::kPlaneChanged) || c.has(app::kSubstancesChanged)) update_slice();
  });
  update_slice();
}

SlicePanel::~SlicePanel() { model_.unsubscribe(listener_); }

void SlicePanel::update_slice() {
  const app::PlaneRect& p = model_.plane();
  try {
    slice_ = vtk::plane_slice(model_.volume(), normalise_, model_.substances(), p.origin, p.point1,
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
  setPixmap(QPixmap::fromImage(image.copy())
                .scaled(size(), Qt::KeepAspectRatio, Qt::SmoothTransformation));
}

void SlicePanel::resizeEvent(QResizeEvent* event) {
  QLabel::resizeEvent(event);
  show_slice();
}

}  // namespace bsr::gui
