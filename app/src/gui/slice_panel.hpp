#pragma once
// A slice of the volume, following the scene model: the oblique slice on the plane, or one
// of the three orthogonal slices (axial, coronal, sagittal) through the model's crosshair.
// It shows the original intensities (or the labels' colours without them) with the
// substances' outlines, the crosshair, the patient-side letters at its edges, a scale bar in
// mm and the window/level. As in 3D Slicer and ITK-SNAP: a left click or drag moves the
// crosshair (the other slices follow), the wheel steps an orthogonal slice through the grid's
// slices, a right-drag sets the window/level (horizontal: window, vertical: level), and the
// pointer's position is described (substance, voxel, mm, intensity) for the readout. In the
// model's Ruler mode a left drag lays a ruler, in Fiducial mode a click places a point; the
// rulers and fiducials that lie on the slice are drawn with their lengths and names.
#include <QLabel>

class QPainter;

#include <optional>

#include "bsr/frame.hpp"
#include "bsr/volume.hpp"
#include "model/ortho_slices.hpp"
#include "model/scene_model.hpp"

namespace bsr::gui {

class SlicePanel : public QLabel {
  Q_OBJECT

 public:
  // `axis`: the orthogonal slice through the crosshair; none: the slice on the plane.
  explicit SlicePanel(app::SceneModel& model, std::optional<app::SliceAxis> axis = std::nullopt,
                      QWidget* parent = nullptr);
  ~SlicePanel() override;

  std::optional<app::SliceAxis> axis() const { return axis_; }
  // The image shown (384 pixels on its longer side), before the overlays, and the rectangle
  // it is of (world mm). A hidden panel makes its image when it is shown.
  const Frame& slice() const { return slice_; }
  const app::PlaneRect& rect() const { return rect_; }
  // The world point under a position in the panel; nullopt off the image.
  std::optional<glm::dvec3> world_at(const QPoint& position) const;
  // The panel position a world point projects to (tests click there).
  QPoint position_of(const glm::dvec3& world) const;
  // What is at a position: the substance (label), voxel ijk, LPS mm and intensity of the
  // nearest voxel; "outside the volume" off the grid, empty off the image.
  QString describe(const QPoint& position) const;
  // Moves an orthogonal slice by n of the grid's slices along its normal (the wheel does it:
  // up is +n, toward the patient's left, posterior or superior).
  void step(int n);
  // The letters at the image's edges (tests).
  const app::EdgeLetters& letters() const { return letters_; }

 signals:
  // The slice could not be made (the message names why); the panel keeps the last one.
  void failed(const QString& why);
  // The pointer moved over the panel: describe() there.
  void pointed(const QString& text);

 protected:
  void resizeEvent(QResizeEvent* event) override;
  void showEvent(QShowEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;

 private:
  void on_model_changed(const app::Change& change);
  app::PlaneRect wanted_rect() const;
  void update_slice();
  void show_slice();
  // Where the image lies in the panel (scaled to fit, centred).
  QRect image_rect() const;
  void move_crosshair(const QPoint& position);
  // How far off the slice a ruler's end or a fiducial may lie and still be drawn on it.
  double on_slice_mm() const;
  void draw_measurements(QPainter& paint, int w, int h) const;

  app::SceneModel& model_;
  std::optional<app::SliceAxis> axis_;
  int listener_ = -1;
  Frame slice_;
  app::PlaneRect rect_;
  app::EdgeLetters letters_;
  bool stale_ = true;  // the model changed while the panel was hidden
  // A left drag moves the crosshair; a right-drag: where it started, and the window/level
  // then.
  bool pointing_ = false;
  bool adjusting_ = false;
  // A ruler being drawn (Ruler mode): its first end, and where the pointer is now.
  std::optional<glm::dvec3> ruler_from_;
  glm::dvec3 ruler_to_{0.0};
  QPoint drag_from_;
  app::WindowLevel drag_start_;
};

}  // namespace bsr::gui
