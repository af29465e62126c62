#pragma once
// A prop that draws a BSR frame into a VTK renderer with BSR's depth, so polygonal props
// (the plane widget, a frame model, a wand) are hidden behind BSR surfaces or drawn in front
// of them as the geometry says. The frame is drawn as a viewport-filling quad whose fragment
// shader writes the frame's colour and, from its view-space depth, gl_FragDepth; pixels with
// no substance are discarded, leaving whatever else the renderer draws there.
#include <vtkProp.h>

#include <memory>

#include "bsr/frame.hpp"

class vtkWindow;
class vtkViewport;

class vtkBSRImageActor : public vtkProp {
 public:
  static vtkBSRImageActor* New();
  vtkTypeMacro(vtkBSRImageActor, vtkProp)

      // The frame to show (not copied: it must outlive the next render or the next SetFrame).
      // Its depth_mm is BSR's view-space depth w, measured from the plane through the volume's
      // centre; `center_distance_mm` is the camera's distance to that plane, so the depth along
      // the camera's axis is center_distance_mm + w. The renderer's camera must be the frame's
      // view (bsr::vtk::apply_view).
      void SetFrame(const bsr::Frame* frame, double center_distance_mm);

  // The volume's world bounds, so that a renderer resetting its clipping range keeps the
  // BSR surfaces inside it.
  void SetVolumeBounds(const double bounds[6]);
  double* GetBounds() override;

  int RenderOpaqueGeometry(vtkViewport* viewport) override;
  vtkTypeBool HasTranslucentPolygonalGeometry() override { return 0; }
  void ReleaseGraphicsResources(vtkWindow* window) override;

 protected:
  vtkBSRImageActor();
  ~vtkBSRImageActor() override;

 private:
  vtkBSRImageActor(const vtkBSRImageActor&) = delete;
  void operator=(const vtkBSRImageActor&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Internal;
};
