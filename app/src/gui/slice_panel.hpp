#pragma once
// The slice on the plane: the plane's cut through the original intensities (or the labels'
// colours without them), with the substances' outlines, following the scene model. A
// right-drag sets the model's window/level as in 3D Slicer and ITK-SNAP (horizontal: window,
// vertical: level), and the slice shows the values in its corner.
#include <QLabel>

#include "bsr/frame.hpp"
#include "bsr/volume.hpp"
#include "model/scene_model.hpp"

namespace bsr::gui {

class SlicePanel : public QLabel {
  Q_OBJECT

 public:
  explicit SlicePanel(app::SceneModel& model, QWidget* parent = nullptr);
  ~SlicePanel() override;

  // The image shown (384 pixels on its longer side).
  const Frame& slice() const { return slice_; }

 signals:
  // The slice could not be made (the message names why); the panel keeps the last one.
  void failed(const QString& why);

 protected:
  void resizeEvent(QResizeEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;

 private:
  void update_slice();
  void show_slice();

  app::SceneModel& model_;
  int listener_ = -1;
  Frame slice_;
  // A right-drag: where it started, and the window/level then.
  bool adjusting_ = false;
  QPoint drag_from_;
  app::WindowLevel drag_start_;
};

}  // namespace bsr::gui
