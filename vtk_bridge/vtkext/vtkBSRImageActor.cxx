#include "vtkBSRImageActor.h"

#include <vtkCamera.h>
#include <vtkObjectFactory.h>
#include <vtkOpenGLQuadHelper.h>
#include <vtkOpenGLRenderUtilities.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkOpenGLShaderCache.h>
#include <vtkOpenGLState.h>
#include <vtkRenderer.h>
#include <vtkShaderProgram.h>
#include <vtkSmartPointer.h>
#include <vtkTextureObject.h>
#include <vtk_glew.h>

#include <chrono>
#include <cmath>
#include <exception>
#include <vector>

#include "bsr_vtk/camera_sync.hpp"

vtkStandardNewMacro(vtkBSRImageActor);

struct vtkBSRImageActor::Internals {
  std::shared_ptr<bsr::Renderer> Bsr;
  const bsr::Frame* Frame = nullptr;
  double Bounds[6] = {0, 0, 0, 0, 0, 0};
  bool HasBounds = false;
  double CenterDistance = 0.0;
  Work LastWork;
  std::uint64_t FramesMade = 0;
  vtkMTimeType CameraMTime = 0;
  bool Dirty = true;                 // a new frame: colour and depth to upload
  double UsedRange[2] = {0.0, 0.0};  // the clipping range the depth texture was made for
  double UsedDistance = 0.0;         // and the camera's distance
  std::vector<float> Depth;          // rows bottom-first, as the texture wants them
  std::vector<unsigned char> Colour;
  vtkSmartPointer<vtkTextureObject> ColourTexture;
  vtkSmartPointer<vtkTextureObject> DepthTexture;
  std::unique_ptr<vtkOpenGLQuadHelper> Quad;
};

vtkBSRImageActor::vtkBSRImageActor() : Internal(std::make_unique<Internals>()) {}
vtkBSRImageActor::~vtkBSRImageActor() = default;

void vtkBSRImageActor::SetBsrRenderer(std::shared_ptr<bsr::Renderer> renderer) {
  Internals& m = *this->Internal;
  m.Bsr = std::move(renderer);
  m.Frame = nullptr;
  m.Dirty = true;
  m.HasBounds = m.Bsr != nullptr;
  if (m.Bsr) bsr::vtk::world_bounds(m.Bsr->volume(), m.Bounds);
  this->Modified();
}

const bsr::Frame* vtkBSRImageActor::GetFrame() const { return this->Internal->Frame; }
const vtkBSRImageActor::Work& vtkBSRImageActor::GetLastWork() const {
  return this->Internal->LastWork;
}
std::uint64_t vtkBSRImageActor::GetFramesMade() const { return this->Internal->FramesMade; }
vtkMTimeType vtkBSRImageActor::GetDrawnCameraMTime() const { return this->Internal->CameraMTime; }

namespace {

// Exact comparison: a camera that did not move gives the same view bit for bit, and then
// BSR must not re-project (moving the plane or an opacity only recomposites).
bool same_view(const bsr::View& a, const bsr::View& b) {
  return a.rotation == b.rotation && a.pixel_mm == b.pixel_mm && a.width == b.width &&
         a.height == b.height && a.pan_px == b.pan_px;
}

}  // namespace

const bsr::Frame* vtkBSRImageActor::UpdateFrame(vtkViewport* viewport) {
  Internals& m = *this->Internal;
  auto* renderer = vtkRenderer::SafeDownCast(viewport);
  if (!renderer || !m.Bsr) return nullptr;
  const int* size = renderer->GetSize();
  if (size[0] <= 0 || size[1] <= 0) return nullptr;
  vtkCamera* camera = renderer->GetActiveCamera();
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const bsr::View view = bsr::vtk::view_from_camera(camera, m.Bsr->volume(), size[0], size[1]);
    if (!same_view(view, m.Bsr->view())) m.Bsr->set_view(view);
    const bsr::Stats before = m.Bsr->stats();
    m.Frame = &m.Bsr->render();
    const bsr::Stats& after = m.Bsr->stats();
    m.CameraMTime = camera->GetMTime();
    // The depth texture is measured from the camera: a frame BSR kept (the same view) still
    // needs this camera's distance (a new actor, or a camera moved along its axis).
    m.CenterDistance = camera->GetDistance();
    if (after.frames != before.frames) {
      for (std::size_t s = 0; s < bsr::kStageCount; ++s) {
        m.LastWork.stages.stages[s].runs = after.stages[s].runs - before.stages[s].runs;
        m.LastWork.stages.stages[s].total_ms = after.stages[s].total_ms - before.stages[s].total_ms;
      }
      m.Dirty = true;
      ++m.FramesMade;
      m.LastWork.ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    }
  } catch (const std::exception& e) {
    vtkErrorMacro(<< e.what());
    return nullptr;
  }
  return m.Frame;
}

double* vtkBSRImageActor::GetBounds() {
  return this->Internal->HasBounds ? this->Internal->Bounds : nullptr;
}

void vtkBSRImageActor::ReleaseGraphicsResources(vtkWindow* window) {
  Internals& m = *this->Internal;
  if (m.ColourTexture) m.ColourTexture->ReleaseGraphicsResources(window);
  if (m.DepthTexture) m.DepthTexture->ReleaseGraphicsResources(window);
  if (m.Quad) m.Quad->ReleaseGraphicsResources(window);
  m.Quad.reset();
  m.Dirty = true;
}

int vtkBSRImageActor::RenderOpaqueGeometry(vtkViewport* viewport) {
  Internals& m = *this->Internal;
  auto* renderer = vtkRenderer::SafeDownCast(viewport);
  if (!this->UpdateFrame(viewport) || m.Frame->width <= 0 || m.Frame->height <= 0) return 0;
  auto* window = vtkOpenGLRenderWindow::SafeDownCast(renderer->GetRenderWindow());
  if (!window) return 0;
  const bsr::Frame& f = *m.Frame;
  const int w = f.width, h = f.height;

  // Window depth of an orthographic camera is linear in the distance d along its axis:
  // (d - near) / (far - near). Pixels without a substance get 2, which the shader discards.
  double range[2];
  renderer->GetActiveCamera()->GetClippingRange(range);
  const double scale = 1.0 / (range[1] - range[0]);
  // Depth depends on the camera's clipping range too, which a renderer may reset without
  // BSR drawing anew: then only the depth texture is made again.
  const bool range_changed = range[0] != m.UsedRange[0] || range[1] != m.UsedRange[1] ||
                             m.CenterDistance != m.UsedDistance;
  if (m.Dirty || range_changed || m.Depth.size() != f.pixel_count()) {
    const bool new_frame = m.Dirty || m.Depth.size() != f.pixel_count();
    m.Depth.resize(f.pixel_count());
    if (new_frame) m.Colour.resize(f.pixel_count() * 4);
    for (int y = 0; y < h; ++y) {
      const int src = h - 1 - y;  // BSR's first row is the top, OpenGL's the bottom
      for (int x = 0; x < w; ++x) {
        const std::size_t i = static_cast<std::size_t>(src) * w + x;
        const std::size_t o = static_cast<std::size_t>(y) * w + x;
        const float d = f.depth_mm[i];
        m.Depth[o] =
            std::isfinite(d) ? static_cast<float>((m.CenterDistance + d - range[0]) * scale) : 2.0f;
        if (new_frame) {
          for (int c = 0; c < 4; ++c) m.Colour[4 * o + c] = f.rgba[4 * i + c];
        }
      }
    }
    if (!m.ColourTexture) {
      m.ColourTexture = vtkSmartPointer<vtkTextureObject>::New();
      m.DepthTexture = vtkSmartPointer<vtkTextureObject>::New();
    }
    m.ColourTexture->SetContext(window);
    m.DepthTexture->SetContext(window);
    if (new_frame) {
      m.ColourTexture->Create2DFromRaw(static_cast<unsigned>(w), static_cast<unsigned>(h), 4,
                                       VTK_UNSIGNED_CHAR, m.Colour.data());
    }
    m.DepthTexture->Create2DFromRaw(static_cast<unsigned>(w), static_cast<unsigned>(h), 1,
                                    VTK_FLOAT, m.Depth.data());
    for (vtkTextureObject* t : {m.ColourTexture.Get(), m.DepthTexture.Get()}) {
      t->SetMinificationFilter(vtkTextureObject::Nearest);
      t->SetMagnificationFilter(vtkTextureObject::Nearest);
      t->SetWrapS(vtkTextureObject::ClampToEdge);
      t->SetWrapT(vtkTextureObject::ClampToEdge);
    }
    m.UsedRange[0] = range[0];
    m.UsedRange[1] = range[1];
    m.UsedDistance = m.CenterDistance;
    m.Dirty = false;
  }

  if (!m.Quad) {
    std::string fs = vtkOpenGLRenderUtilities::GetFullScreenQuadFragmentShaderTemplate();
    vtkShaderProgram::Substitute(fs, "//VTK::FSQ::Decl",
                                 "uniform sampler2D bsrColour;\n"
                                 "uniform sampler2D bsrDepth;\n");
    vtkShaderProgram::Substitute(fs, "//VTK::FSQ::Impl",
                                 "  float d = texture(bsrDepth, texCoord).r;\n"
                                 "  if (d > 1.0) discard;\n"
                                 "  gl_FragData[0] = vec4(texture(bsrColour, texCoord).rgb, 1.0);\n"
                                 "  gl_FragDepth = d;\n");
    m.Quad = std::make_unique<vtkOpenGLQuadHelper>(window, nullptr, fs.c_str(), "");
  } else {
    window->GetShaderCache()->ReadyShaderProgram(m.Quad->Program);
  }
  if (!m.Quad->Program || !m.Quad->Program->GetCompiled()) {
    vtkErrorMacro("vtkBSRImageActor: the shader did not compile");
    return 0;
  }
  vtkOpenGLState* state = window->GetState();
  vtkOpenGLState::ScopedglEnableDisable depth_test(state, GL_DEPTH_TEST);
  vtkOpenGLState::ScopedglEnableDisable blend(state, GL_BLEND);
  state->vtkglEnable(GL_DEPTH_TEST);
  state->vtkglDisable(GL_BLEND);
  state->vtkglDepthMask(GL_TRUE);
  m.ColourTexture->Activate();
  m.DepthTexture->Activate();
  m.Quad->Program->SetUniformi("bsrColour", m.ColourTexture->GetTextureUnit());
  m.Quad->Program->SetUniformi("bsrDepth", m.DepthTexture->GetTextureUnit());
  m.Quad->Render();
  m.DepthTexture->Deactivate();
  m.ColourTexture->Deactivate();
  return 1;
}
