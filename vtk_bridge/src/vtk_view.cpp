#include "bsr_vtk/vtk_view.hpp"

#include <vtkActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCommand.h>
#include <vtkMapper.h>
#include <vtkMatrix4x4.h>
#include <vtkPlane.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "bsr/error.hpp"
#include "bsr_io/vtk_messages.hpp"
#include "bsr_vtk/camera_sync.hpp"
#include "bsr_vtk/frame_image.hpp"
#include "bsr_vtk/offscreen_window.hpp"
#include "internal/clip_cap.hpp"
#include "internal/normal_pass.hpp"
#include "internal/vtk_checks.hpp"
#include "views/method_view.hpp"

namespace bsr::vtk {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Identity colours: index + 1 in base 16, one digit per channel (4095 substances), levels 17
// apart, so a rounding error of up to 8 levels never turns one substance into another.
constexpr int kLevels = 16;
constexpr int kStep = 17;

vtkSmartPointer<vtkMatrix4x4> grid_matrix(const Volume& v) {
  auto m = vtkSmartPointer<vtkMatrix4x4>::New();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m->SetElement(r, c, v.direction[c][r]);
    m->SetElement(r, 3, v.origin[r]);
  }
  return m;
}

}  // namespace

const char* to_string(VtkMethod method) {
  switch (method) {
    case VtkMethod::RaycastCpu:
      return "raycast-cpu";
    case VtkMethod::RaycastGpu:
      return "raycast-gpu";
    case VtkMethod::Surface:
      return "surface";
  }
  return "?";
}

const char* to_string(Blend blend) {
  switch (blend) {
    case Blend::Labels:
      return "labels";
    case Blend::Composite:
      return "composite";
    case Blend::MaximumIntensity:
      return "mip";
    case Blend::Average:
      return "average";
  }
  return "?";
}

VtkMethod parse_vtk_method(const std::string& text) {
  for (auto m : {VtkMethod::RaycastCpu, VtkMethod::RaycastGpu, VtkMethod::Surface}) {
    if (text == to_string(m)) return m;
  }
  throw Error("method '" + text + "' is not one of bsr, raycast-cpu, raycast-gpu, surface");
}

Blend parse_blend(const std::string& text) {
  for (auto b : {Blend::Labels, Blend::Composite, Blend::MaximumIntensity, Blend::Average}) {
    if (text == to_string(b)) return b;
  }
  throw Error("blend '" + text + "' is not one of labels, composite, mip, average");
}

void VtkView::identity_colour(std::size_t index, double rgb[3]) {
  std::size_t code = index + 1;
  for (int c = 2; c >= 0; --c) {
    rgb[c] = static_cast<double>((code % kLevels) * kStep) / 255.0;
    code /= kLevels;
  }
}

std::int32_t VtkView::decode_identity(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  int code = 0;
  for (std::uint8_t x : {r, g, b}) code = code * kLevels + (x + kStep / 2) / kStep;
  return code == 0 ? Frame::kNoSubstance : code - 1;
}

struct VtkView::Impl {
  std::shared_ptr<const Volume> volume;
  std::vector<Substance> substances;
  VtkViewOptions options;
  View view;
  std::optional<ClipPolygon> clip;

  vtkSmartPointer<vtkRenderer> renderer = vtkSmartPointer<vtkRenderer>::New();
  vtkSmartPointer<vtkRenderWindow> window;
  vtkSmartPointer<vtkMatrix4x4> matrix;
  vtkSmartPointer<vtkPlane> plane = vtkSmartPointer<vtkPlane>::New();
  vtkSmartPointer<vtkPlane> volume_plane = vtkSmartPointer<vtkPlane>::New();
  io::VtkErrorTrap trap;
  io::VtkErrorTrap window_trap{true};

  // The method: the label or intensity ray cast, or the label surfaces (views/).
  std::unique_ptr<detail::MethodView> method;
  vtkSmartPointer<vtkCallbackCommand> start_observer;  // start_frame, on each frame's start

  // The cut's cap, drawn in a layer of its own over the view (cap_layer, layer 1, sharing the
  // camera and testing against the view's depth): a cap as transparent as its substance must
  // blend over what lies behind the plane, and VTK draws translucent geometry before volumes,
  // so in the view's own renderer the ray cast behind the cut would be laid over it.
  vtkSmartPointer<vtkRenderer> cap_layer = vtkSmartPointer<vtkRenderer>::New();
  // The cut's cap: the clip polygon resliced through the grid, one quad per texel that lies in
  // a visible, permeable substance, coloured by the original intensity, with its opacity.
  vtkSmartPointer<vtkActor> cap;
  bool cap_dirty = false, cap_usable = false;
  glm::dvec3 cap_normal{0.0};
  IntensityNormalisation intensity;

  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  // The renderer may outlive the view (a window holds it): its observer must not call back.
  ~Impl() {
    if (start_observer) renderer->RemoveObserver(start_observer);
  }

  detail::ViewScene scene() {
    return detail::ViewScene{*volume, substances, options, renderer, matrix, trap};
  }

  void update_cap(const glm::dvec3& n, bool usable) {
    if (cap) {
      cap_layer->RemoveActor(cap);
      cap = nullptr;
    }
    if (!usable) return;
    const std::vector<glm::dvec3> outline = detail::cap_outline(*volume, *clip, n);
    if (outline.empty()) return;
    cap =
        detail::make_clip_cap(*volume, substances, outline, n, intensity, options.identity_colours);
    if (cap) cap_layer->AddActor(cap);
  }

  void ensure_window();

  // Before each frame of the view: the cap's layer looks through the view's camera (whoever
  // set it), and the method gets its say (the polygon cut's projection).
  void start_frame() {
    if (cap_layer->GetActiveCamera() != renderer->GetActiveCamera()) {
      cap_layer->SetActiveCamera(renderer->GetActiveCamera());
    }
    method->start_frame();
  }

  // The clip plane removes what lies between it and the viewer: its normal is turned away
  // from the viewer (VTK keeps the side a clipping plane's normal points to).
  // The cap depends on the polygon and the substances, not the view: rebuilt only for those.
  void update_clip(bool rebuild_cap = true) {
    const bool on = clip && clip->vertices.size() >= 3;
    glm::dvec3 n(0.0);
    if (on) {
      const auto& p = clip->vertices;
      n = glm::cross(p[1] - p[0], p[2] - p[0]);
    }
    const bool usable = on && glm::length(n) > 0.0;
    if (usable) {
      n = glm::normalize(n);
      // Seen edge-on the normal is kept as it is, as BSR keeps that side
      // (ClipPolygon::kEdgeOnCosine).
      if (glm::dot(n, view.forward()) < -ClipPolygon::kEdgeOnCosine) n = -n;
      plane->SetOrigin(clip->vertices[0].x, clip->vertices[0].y, clip->vertices[0].z);
      plane->SetNormal(n.x, n.y, n.z);
      // The ray cast starts half a voxel behind the plane: on the plane itself, at equal
      // depth, the GPU mapper's samples and the cap's fragments would fight.
      const glm::dvec3 o =
          clip->vertices[0] +
          0.5 * std::min({volume->spacing.x, volume->spacing.y, volume->spacing.z}) * n;
      volume_plane->SetOrigin(o.x, o.y, o.z);
      volume_plane->SetNormal(n.x, n.y, n.z);
    }
    // The cap is built lazily (prepare_frame): several edits before one frame cost one reslice.
    if (rebuild_cap) {
      cap_dirty = true;
      cap_normal = n;
      cap_usable = usable;
    }
    method->cut(usable ? &*clip : nullptr, plane, volume_plane);
  }
};

VtkView::VtkView(std::shared_ptr<const Volume> volume, std::vector<Substance> substances,
                 VtkViewOptions options)
    : impl_(std::make_unique<Impl>()) {
  if (!volume) throw Error("VtkView: no volume");
  volume->validate();
  if (volume->labels.empty()) throw Error("VtkView: the volume has no labels");
  if (volume->dims[0] > std::numeric_limits<int>::max() ||
      volume->dims[1] > std::numeric_limits<int>::max() ||
      volume->dims[2] > std::numeric_limits<int>::max()) {
    throw Error("VtkView: the grid is too large for VTK's int extents");
  }
  for (const auto& s : substances) s.validate();
  if (!(options.sample_distance_voxels > 0.0) || !std::isfinite(options.sample_distance_voxels)) {
    throw Error("VtkView: sample distance " + std::to_string(options.sample_distance_voxels) +
                " voxels must be positive");
  }
  if (options.smoothing_iterations < 0 || options.smoothing_iterations > 1000) {
    throw Error("VtkView: smoothing iterations " + std::to_string(options.smoothing_iterations) +
                " must be in [0, 1000]");
  }
  impl_->volume = std::move(volume);
  impl_->substances = std::move(substances);
  impl_->options = options;
  impl_->matrix = grid_matrix(*impl_->volume);
  // The same normalisation as bsr::Renderer's, so the cut's grey levels match BSR's.
  impl_->intensity = impl_->volume->intensity_normalisation();
  impl_->renderer->SetBackground(0, 0, 0);
  impl_->renderer->GetActiveCamera()->ParallelProjectionOn();
  vtkRenderer* cap = impl_->cap_layer;
  cap->SetLayer(1);
  cap->SetInteractive(0);
  cap->SetPreserveDepthBuffer(1);  // what stands in front of the cut hides it
  cap->SetActiveCamera(impl_->renderer->GetActiveCamera());
  impl_->start_observer = vtkSmartPointer<vtkCallbackCommand>::New();
  impl_->start_observer->SetClientData(impl_.get());
  impl_->start_observer->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
    static_cast<Impl*>(self)->start_frame();
  });
  impl_->renderer->AddObserver(vtkCommand::StartEvent, impl_->start_observer);
  const detail::ViewScene scene = impl_->scene();
  if (options.method == VtkMethod::Surface) {
    impl_->method = detail::make_label_surfaces(scene);
  } else if (options.blend == Blend::Labels) {
    impl_->method = detail::make_label_raycast(scene);
  } else {
    impl_->method = detail::make_intensity_raycast(scene);
  }
  set_view(View::anterior(256, 256, 2.0 * impl_->volume->bounding_radius_mm() / 256.0));
}

VtkView::~VtkView() = default;

vtkRenderer* VtkView::renderer() const { return impl_->renderer; }
vtkRenderer* VtkView::cap_layer() const { return impl_->cap_layer; }
const VtkViewOptions& VtkView::options() const { return impl_->options; }
double VtkView::preparation_ms() const { return impl_->method->preparation_ms(); }

void VtkView::set_view(const View& view) {
  view.validate();
  impl_->view = view;
  apply_view(impl_->renderer->GetActiveCamera(), *impl_->volume, view);
  impl_->update_clip(false);
}

void VtkView::follow_camera() {
  vtkCamera* cam = impl_->renderer->GetActiveCamera();
  if (!cam->GetParallelProjection()) return;
  impl_->view = view_from_camera(cam, *impl_->volume, impl_->view.width, impl_->view.height);
  impl_->update_clip(false);
}

bool VtkView::clip_ignores_permeability() const {
  return impl_->method->cut_ignores_permeability();
}

std::string VtkView::notes() const {
  std::string out;
  if (clip_ignores_permeability())
    out += "  (one volume: the plane cuts non-permeable substances too)";
  const Volume& v = *impl_->volume;
  const bool raycast = impl_->options.method == VtkMethod::RaycastCpu ||
                       impl_->options.method == VtkMethod::RaycastGpu;
  if (raycast && (v.dims[0] == 1 || v.dims[1] == 1 || v.dims[2] == 1)) {
    out += "  (one voxel thick: the ray cast has no depth to sample)";
  }
  return out;
}

void VtkView::set_clip(const std::optional<ClipPolygon>& clip, bool with_cap) {
  if (clip) clip->validate();
  impl_->clip = clip;
  if (!with_cap) {
    if (impl_->cap) impl_->cap_layer->RemoveActor(impl_->cap);
    impl_->cap = nullptr;
    impl_->cap_dirty = false;
  }
  impl_->update_clip(with_cap);
}

void VtkView::prepare_frame() {
  if (!impl_->cap_dirty) return;
  impl_->cap_dirty = false;
  impl_->update_cap(impl_->cap_normal, impl_->cap_usable);
}

void VtkView::set_substance(std::size_t index, const Substance& substance) {
  if (index >= impl_->substances.size()) {
    throw Error("VtkView: substance " + std::to_string(index) + " does not exist");
  }
  substance.validate();
  if (substance.label != impl_->substances[index].label) {
    throw Error("VtkView: a substance's label cannot change");
  }
  impl_->substances[index] = substance;
  impl_->method->substance_changed(index);
  impl_->update_clip();  // the cap shows the substances
}

void VtkView::Impl::ensure_window() {
  if (!window) {
    window = new_offscreen_window(to_string(options.method));
    window->SetMultiSamples(0);  // an identity colour must not blend with its neighbours
    window->SetNumberOfLayers(2);
    window->AddRenderer(renderer);
    window->AddRenderer(cap_layer);
    window_trap.watch(window);
  }
  window->SetSize(view.width, view.height);
}

Frame VtkView::render_offscreen(double* frame_ms) {
  Impl& m = *impl_;
  m.ensure_window();
  prepare_frame();
  const auto t0 = Clock::now();
  m.window->Render();
  Frame f = read_window(m.window);
  if (frame_ms) *frame_ms = ms_since(t0);
  detail::check(m.window_trap, to_string(m.options.method));
  detail::check(m.trap, to_string(m.options.method));
  if (m.options.identity_colours) {
    f.substance.assign(f.pixel_count(), Frame::kNoSubstance);
    for (std::size_t i = 0; i < f.pixel_count(); ++i) {
      f.substance[i] = decode_identity(f.rgba[4 * i], f.rgba[4 * i + 1], f.rgba[4 * i + 2]);
    }
  }
  return f;
}

bool VtkView::has_geometry_depth() const { return impl_->method->has_depth(); }
bool VtkView::has_geometry_normals() const { return impl_->method->has_normals(); }

Frame VtkView::render_geometry() {
  Impl& m = *impl_;
  m.ensure_window();
  prepare_frame();
  const int w = m.view.width, h = m.view.height;
  const bool normals = has_geometry_normals();
  // The cap, unlit, shows the plane's normal facing the viewer in view coordinates
  // (x right, y up, z toward the viewer: BSR's right, -down, -forward).
  const glm::dvec3 r = m.view.right(), d = m.view.down(), f = m.view.forward();
  if (m.cap && normals) {
    glm::dvec3 n = m.cap_normal;
    if (glm::dot(n, f) > 0.0) n = -n;
    const glm::dvec3 vc(glm::dot(n, r), -glm::dot(n, d), -glm::dot(n, f));
    detail::set_cap_flat(m.cap, true, 0.5 * vc + 0.5);
  }
  std::vector<float> z(static_cast<std::size_t>(w) * h, 1.0f);
  Frame out;
  m.method->geometry_pass(true);
  try {
    m.window->Render();
    out = read_window(m.window);
    if (!m.method->depth_image(z)) m.window->GetZbufferData(0, 0, w - 1, h - 1, z.data());
  } catch (...) {
    m.method->geometry_pass(false);
    if (m.cap && normals) detail::set_cap_flat(m.cap, false, glm::dvec3(0.0));
    throw;
  }
  m.method->geometry_pass(false);
  if (m.cap && normals) detail::set_cap_flat(m.cap, false, glm::dvec3(0.0));
  detail::check(m.window_trap, to_string(m.options.method));
  detail::check(m.trap, to_string(m.options.method));
  // The z-buffer of a parallel projection is linear in the distance along the direction of
  // projection between the clipping range's ends; BSR's depth is w = forward . (x - centre).
  vtkCamera* cam = m.renderer->GetActiveCamera();
  double range[2], pos[3];
  cam->GetClippingRange(range);
  cam->GetPosition(pos);
  const double w_camera =
      glm::dot(f, glm::dvec3(pos[0], pos[1], pos[2]) - m.volume->center_world());
  out.depth_mm.assign(out.pixel_count(), std::numeric_limits<float>::infinity());
  if (normals) out.normal.assign(out.pixel_count(), glm::vec3(0.0f));
  const bool depth = has_geometry_depth();
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const float zb = z[static_cast<std::size_t>(h - 1 - y) * w + x];  // VTK's rows bottom-up
      const std::size_t p = static_cast<std::size_t>(y) * w + x;
      if (!(zb < 1.0f)) continue;
      if (depth) {
        out.depth_mm[p] = static_cast<float>(w_camera + range[0] +
                                             static_cast<double>(zb) * (range[1] - range[0]));
      }
      if (normals) {
        const glm::dvec3 vc = detail::decode_normal(&out.rgba[4 * p]);
        out.normal[p] = glm::vec3(vc.x * r - vc.y * d - vc.z * f);
      }
    }
  }
  return out;
}

}  // namespace bsr::vtk
