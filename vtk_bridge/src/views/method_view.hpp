#pragma once
// The VTK views' methods, one class each behind one interface, as vtkFixedPointVolumeRayCast-
// Mapper's helpers are: the label ray cast and the intensity ray cast (raycast_view.cpp), the
// label surfaces (surface_view.cpp). VtkView (vtk_view.cpp) owns what every method shares (the
// renderer and its camera, the clip plane, the cut's cap, the offscreen window) and gives the
// method its scene; the method puts its props in the renderer and keeps them up to date.
#include <cstddef>
#include <memory>
#include <vector>

#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkPlane.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>

#include "bsr/clip_polygon.hpp"
#include "bsr/substance.hpp"
#include "bsr/volume.hpp"
#include "bsr_io/vtk_messages.hpp"
#include "bsr_vtk/vtk_view.hpp"

namespace bsr::vtk::detail {

// What a method draws from: the VtkView's own state, which outlives the method. The
// substances change in place (never in number); the method hears of each change.
struct ViewScene {
  const Volume& volume;
  const std::vector<Substance>& substances;
  const VtkViewOptions& options;
  vtkRenderer* renderer;
  vtkMatrix4x4* grid_matrix;  // the grid image (spacing applied, origin zero) to the world
  io::VtkErrorTrap& trap;     // the VTK objects' errors, checked by VtkView
};

class MethodView {
 public:
  explicit MethodView(const ViewScene& scene) : scene_(scene) {}
  virtual ~MethodView() = default;
  MethodView(const MethodView&) = delete;
  MethodView& operator=(const MethodView&) = delete;

  // Substance `index` changed (its label never does).
  virtual void substance_changed(std::size_t index) = 0;
  // The cut: `plane` keeps the side its normal points to (away from the viewer), and
  // `volume_plane` is the same plane half a voxel further back, for volumes (VtkView says
  // why). Null clip: nothing is cut.
  virtual void cut(const ClipPolygon* clip, vtkPlane* plane, vtkPlane* volume_plane) = 0;
  // Before each frame, on the renderer's StartEvent.
  virtual void start_frame() {}
  // Where the method cannot cut as BSR does, for the captions: every substance, permeable or
  // not (one volume).
  virtual bool cut_ignores_permeability() const { return false; }

  // The geometry pass (VtkView::render_geometry): switched on for one frame, then off.
  // has_depth: the frame's depth can be read, from the z-buffer unless depth_image gives it
  // (window depths, VTK's rows bottom-up). has_normals: the pass's colours are normals
  // (normal_pass.hpp).
  virtual bool has_depth() const { return true; }
  virtual bool has_normals() const { return false; }
  virtual void geometry_pass(bool on) { (void)on; }
  virtual bool depth_image(std::vector<float>& z) {
    (void)z;
    return false;
  }

  // Time spent building the method's data (surface extraction), ms.
  double preparation_ms() const { return preparation_ms_; }

 protected:
  ViewScene scene_;
  double preparation_ms_ = 0.0;
};

// Throws bsr::Error for what the method cannot do (an intensity blend without intensities,
// the CPU mapper's missing average blend).
std::unique_ptr<MethodView> make_label_raycast(const ViewScene& scene);
std::unique_ptr<MethodView> make_intensity_raycast(const ViewScene& scene);
std::unique_ptr<MethodView> make_label_surfaces(const ViewScene& scene);

// The grid as VTK sees it: spacing applied, origin zero, axes aligned (grid_matrix places it).
// The arrays point into the shared Volume, which the view keeps alive: no copy.
vtkSmartPointer<vtkImageData> grid_image(const Volume& v, bool intensity);

}  // namespace bsr::vtk::detail
