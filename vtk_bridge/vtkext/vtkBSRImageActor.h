#pragma once
// A prop that renders BSR into a VTK renderer with BSR's depth, so polygonal props (the plane
// widget, a frame model, a wand) are hidden behind BSR surfaces or drawn in front of them as
// the geometry says. At each render it reads the view from the renderer's active camera and
// the viewport's size (bsr::vtk::view_from_camera), hands it to the BSR renderer it holds if
// it changed, and draws the frame BSR returns as a viewport-filling quad whose fragment shader
// writes the frame's colour and, from its view-space depth, gl_FragDepth; pixels with no
// substance are discarded, leaving whatever else the renderer draws there. Only a new frame
// is uploaded again. Nothing calls back into the application, and the frame it draws is the
// BSR renderer's own, kept alive with it.
#include <vtkProp.h>
#include <vtkType.h>

#include <cstdint>
#include <memory>

#include "bsr/frame.hpp"
#include "bsr/renderer.hpp"
#include "bsr/stats.hpp"
#include "bsrVtkExtModule.h"  // BSRVTKEXT_EXPORT

class vtkWindow;
class vtkViewport;

class BSRVTKEXT_EXPORT vtkBSRImageActor : public vtkProp {
 public:
  static vtkBSRImageActor* New();
  vtkTypeMacro(vtkBSRImageActor, vtkProp)

      // The BSR renderer to draw (shared: the actor keeps it alive). Its volume's world bounds
      // become the prop's, so a renderer resetting its clipping range keeps the surfaces in.
      void SetBsrRenderer(std::shared_ptr<bsr::Renderer> renderer);

  // The frame drawn last (BSR's own, valid until the next render), or null before any.
  const bsr::Frame* GetFrame() const;
  // The last render that made a new frame: its stages' runs and times, and its wall time
  // (the view and BSR's stages). A render that only redrew the frame held leaves it.
  struct Work {
    bsr::Stats stages;
    double ms = 0.0;
  };
  const Work& GetLastWork() const;
  // How many renders made a new frame, and the camera's MTime at the last render.
  std::uint64_t GetFramesMade() const;
  vtkMTimeType GetDrawnCameraMTime() const;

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

  // BSR's frame for the renderer's camera and size; null (after a vtkErrorMacro, which the
  // application sees as an ErrorEvent) if BSR refused the view.
  const bsr::Frame* UpdateFrame(vtkViewport* viewport);

  struct Internals;
  std::unique_ptr<Internals> Internal;
};
