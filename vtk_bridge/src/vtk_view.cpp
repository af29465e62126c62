#include "bsr_vtk/vtk_view.hpp"

#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkFixedPointVolumeRayCastMapper.h>
#include <vtkFloatArray.h>
#include <vtkGPUVolumeRayCastMapper.h>
#include <vtkImageData.h>
#include <vtkMapper.h>
#include <vtkMatrix4x4.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPlane.h>
#include <vtkPointData.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkUnsignedShortArray.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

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
#include "internal/label_surfaces.hpp"
#include "internal/normal_pass.hpp"
#include "internal/prism_cut.hpp"
#include "internal/vtk_checks.hpp"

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

// The grid as VTK sees it: spacing applied, origin zero, axes aligned (grid_matrix places it).
// The arrays point into the shared Volume, which the view keeps alive: no copy.
vtkSmartPointer<vtkImageData> grid_image(const Volume& v, bool intensity) {
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(static_cast<int>(v.dims[0]), static_cast<int>(v.dims[1]),
                       static_cast<int>(v.dims[2]));
  image->SetSpacing(v.spacing.x, v.spacing.y, v.spacing.z);
  image->SetOrigin(0, 0, 0);
  const auto n = static_cast<vtkIdType>(v.voxel_count());
  if (intensity) {
    auto a = vtkSmartPointer<vtkFloatArray>::New();
    a->SetArray(const_cast<float*>(v.intensity.data()), n, 1);
    a->SetName("intensity");
    image->GetPointData()->SetScalars(a);
  } else {
    auto a = vtkSmartPointer<vtkUnsignedShortArray>::New();
    a->SetArray(const_cast<std::uint16_t*>(v.labels.data()), n, 1);
    a->SetName("labels");
    image->GetPointData()->SetScalars(a);
  }
  return image;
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
  double preparation_ms = 0.0;

  vtkSmartPointer<vtkRenderer> renderer = vtkSmartPointer<vtkRenderer>::New();
  vtkSmartPointer<vtkRenderWindow> window;
  vtkSmartPointer<vtkImageData> image;
  vtkSmartPointer<vtkMatrix4x4> matrix;
  vtkSmartPointer<vtkPlane> plane = vtkSmartPointer<vtkPlane>::New();
  vtkSmartPointer<vtkPlane> volume_plane = vtkSmartPointer<vtkPlane>::New();
  io::VtkErrorTrap trap;
  io::VtkErrorTrap window_trap{true};

  // Ray cast
  vtkSmartPointer<vtkVolume> prop;
  vtkSmartPointer<vtkVolumeMapper> volume_mapper;
  vtkSmartPointer<vtkColorTransferFunction> colours;
  vtkSmartPointer<vtkPiecewiseFunction> opacities;
  // Surface: one actor per substance (nullptr where it has no voxels)
  std::vector<vtkSmartPointer<vtkActor>> actors;
  // A polygon cut (ClipExtent::Polygon) in the surfaces: a clipping plane cannot stop at the
  // polygon's edges, so each permeable substance's fragment shader discards what lies in front
  // of the plane inside the polygon's projection (detail::kPrismCut); the renderer's StartEvent
  // gives it the projection for the frame's camera (update_prism).
  bool prism = false;
  vtkSmartPointer<vtkCallbackCommand> start_observer;  // start_frame, on each frame's start

  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  // The renderer may outlive the view (a window holds it): its observer must not call back.
  ~Impl() {
    if (start_observer) renderer->RemoveObserver(start_observer);
  }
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

  void update_cap(const glm::dvec3& n, bool usable) {
    if (cap) {
      cap_layer->RemoveActor(cap);
      cap = nullptr;
    }
    if (!usable) return;
    // The ray casts cut the whole plane whatever the clip asks (clip_ignores_polygon): their
    // cap covers the whole section too.
    ClipPolygon extent = *clip;
    if (raycast()) extent.extent = ClipExtent::WholePlane;
    const std::vector<glm::dvec3> outline = detail::cap_outline(*volume, extent, n);
    if (outline.empty()) return;
    cap =
        detail::make_clip_cap(*volume, substances, outline, n, intensity, options.identity_colours);
    if (cap) cap_layer->AddActor(cap);
  }

  bool raycast() const { return options.method != VtkMethod::Surface; }
  void ensure_window();

  void build_raycast() {
    const Volume& v = *volume;
    const bool labels = options.blend == Blend::Labels;
    if (!labels && !v.has_intensity()) {
      throw Error(std::string("ray cast blend '") + to_string(options.blend) +
                  "' needs an intensity volume; this scene has labels only");
    }
    if (options.method == VtkMethod::RaycastCpu && options.blend == Blend::Average) {
      throw Error("vtkFixedPointVolumeRayCastMapper has no average (X-ray) blend; use raycast-gpu");
    }
    image = grid_image(v, !labels);
    if (options.method == VtkMethod::RaycastCpu) {
      auto m = vtkSmartPointer<vtkFixedPointVolumeRayCastMapper>::New();
      m->SetAutoAdjustSampleDistances(options.adaptive_sampling ? 1 : 0);
      m->SetLockSampleDistanceToInputSpacing(0);
      volume_mapper = m;
    } else {
      auto m = vtkSmartPointer<vtkGPUVolumeRayCastMapper>::New();
      m->SetAutoAdjustSampleDistances(options.adaptive_sampling ? 1 : 0);
      m->SetLockSampleDistanceToInputSpacing(0);
      volume_mapper = m;
    }
    volume_mapper->SetInputData(image);
    trap.watch(volume_mapper);
    switch (options.blend) {
      case Blend::Labels:
      case Blend::Composite:
        volume_mapper->SetBlendModeToComposite();
        break;
      case Blend::MaximumIntensity:
        volume_mapper->SetBlendModeToMaximumIntensity();
        break;
      case Blend::Average:
        volume_mapper->SetBlendModeToAverageIntensity();
        break;
    }
    const double step =
        options.sample_distance_voxels * std::min({v.spacing.x, v.spacing.y, v.spacing.z});
    if (auto* cpu = vtkFixedPointVolumeRayCastMapper::SafeDownCast(volume_mapper)) {
      cpu->SetSampleDistance(static_cast<float>(step));
      cpu->SetInteractiveSampleDistance(static_cast<float>(step));
    } else if (auto* gpu = vtkGPUVolumeRayCastMapper::SafeDownCast(volume_mapper)) {
      gpu->SetSampleDistance(static_cast<float>(step));
    }
    colours = vtkSmartPointer<vtkColorTransferFunction>::New();
    opacities = vtkSmartPointer<vtkPiecewiseFunction>::New();
    auto property = vtkSmartPointer<vtkVolumeProperty>::New();
    property->SetColor(colours);
    property->SetScalarOpacity(opacities);
    property->SetInterpolationType(options.linear_interpolation ? VTK_LINEAR_INTERPOLATION
                                                                : VTK_NEAREST_INTERPOLATION);
    // BSR's opacity is per surface; the ray cast's per unit of depth: one voxel.
    property->SetScalarOpacityUnitDistance(std::min({v.spacing.x, v.spacing.y, v.spacing.z}));
    prop = vtkSmartPointer<vtkVolume>::New();
    prop->SetMapper(volume_mapper);
    prop->SetProperty(property);
    if (options.method == VtkMethod::RaycastCpu && !options.linear_interpolation) {
      // vtkFixedPointVolumeRayCastMapper's nearest sampling takes the voxel whose cell
      // [i, i+1) holds the sample (it floors), not the nearest voxel centre; moving the grid
      // half a voxel back puts each voxel's value over its own box, as BSR and the GPU
      // mapper have it (measured on 4-voxel tiles: 70 % of pixels agreed with BSR before).
      auto shifted = vtkSmartPointer<vtkMatrix4x4>::New();
      shifted->DeepCopy(matrix);
      for (int r = 0; r < 3; ++r) {
        double t = shifted->GetElement(r, 3);
        for (int c = 0; c < 3; ++c) t -= 0.5 * v.direction[c][r] * v.spacing[c];
        shifted->SetElement(r, 3, t);
      }
      prop->SetUserMatrix(shifted);
    } else {
      prop->SetUserMatrix(matrix);
    }
    renderer->AddVolume(prop);
    update_transfer_functions();
  }

  void update_transfer_functions() {
    colours->RemoveAllPoints();
    opacities->RemoveAllPoints();
    vtkVolumeProperty* property = prop->GetProperty();
    if (options.blend != Blend::Labels) {
      // Intensities: a grey ramp over the data range; opacity rising with intensity.
      const auto [lo, hi] = std::minmax_element(volume->intensity.begin(), volume->intensity.end());
      colours->AddRGBPoint(*lo, 0, 0, 0);
      colours->AddRGBPoint(*hi, 1, 1, 1);
      opacities->AddPoint(*lo, 0.0);
      opacities->AddPoint(*hi, options.blend == Blend::Composite ? 0.2 : 1.0);
      property->SetShade(options.blend == Blend::Composite ? 1 : 0);
      return;
    }
    // A step per label: flat over [label - 0.5, label + 0.5), so nearest sampling reads the
    // substance's own colour and opacity; background and unlisted labels are transparent.
    opacities->AddPoint(0.0, 0.0);
    colours->AddRGBPoint(0.0, 0, 0, 0);
    constexpr double kEdge = 0.49;
    for (std::size_t i = 0; i < substances.size(); ++i) {
      const Substance& s = substances[i];
      double rgb[3] = {s.colour.r, s.colour.g, s.colour.b};
      if (options.identity_colours) identity_colour(i, rgb);
      const double a = s.visible ? (options.identity_colours ? 1.0 : s.opacity) : 0.0;
      for (double x : {s.label - kEdge, s.label + kEdge}) {
        colours->AddRGBPoint(x, rgb[0], rgb[1], rgb[2]);
        opacities->AddPoint(x, a);
      }
    }
    property->SetShade(options.identity_colours ? 0 : 1);
    if (!substances.empty()) {
      // One lighting set per volume: the first substance's Table 1 terms.
      const Substance& s = substances.front();
      property->SetAmbient(s.ambient);
      property->SetDiffuse(s.diffuse);
      property->SetSpecular(s.specular);
      property->SetSpecularPower(s.specular_exponent);
    }
  }

  void build_surfaces() {
    const auto t0 = Clock::now();
    image = grid_image(*volume, false);
    actors = detail::extract_label_surfaces(image, *volume, substances, options.marching_cubes,
                                            options.smoothing_iterations, trap);
    for (std::size_t s = 0; s < actors.size(); ++s) {
      if (!actors[s]) continue;
      actors[s]->SetUserMatrix(matrix);
      detail::add_prism_cut(actors[s]);
      if (!options.identity_colours) detail::add_normal_pass(actors[s]);  // lit: it has normals
      renderer->AddActor(actors[s]);
      update_actor(s);
    }
    preparation_ms = ms_since(t0);
  }

  // Before each frame of the view: the cap's layer looks through the view's camera (whoever
  // set it), and the polygon cut gets this frame's projection.
  void start_frame() {
    if (cap_layer->GetActiveCamera() != renderer->GetActiveCamera()) {
      cap_layer->SetActiveCamera(renderer->GetActiveCamera());
    }
    if (!raycast()) update_prism();
  }

  // The polygon's projection for this frame's camera (detail::prism_uniforms), to every
  // permeable substance's shader; the others are not cut.
  void update_prism() {
    const bool on = prism && clip;
    const detail::PrismUniforms u =
        on ? detail::prism_uniforms(renderer, clip->vertices) : detail::PrismUniforms{};
    for (std::size_t s = 0; s < actors.size(); ++s) {
      if (!actors[s]) continue;
      detail::set_prism_uniforms(actors[s], substances[s].permeable ? u : detail::PrismUniforms{});
    }
  }

  void update_actor(std::size_t s) {
    vtkActor* actor = actors[s];
    if (!actor) return;
    const Substance& sub = substances[s];
    vtkProperty* p = actor->GetProperty();
    actor->SetVisibility(sub.visible ? 1 : 0);
    if (options.identity_colours) {
      double rgb[3];
      identity_colour(s, rgb);
      p->SetColor(rgb);
      p->LightingOff();
      p->SetOpacity(1.0);
      return;
    }
    p->SetColor(sub.colour.r, sub.colour.g, sub.colour.b);
    p->SetOpacity(sub.opacity);
    p->SetAmbient(sub.ambient);
    p->SetDiffuse(sub.diffuse);
    p->SetSpecular(sub.specular);
    p->SetSpecularPower(sub.specular_exponent);
    p->SetInterpolationToPhong();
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
      // The ray cast starts half a voxel behind the cap, which is opaque geometry on the
      // plane itself: at equal depth the GPU mapper's samples and the cap's fragments fight.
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
    if (raycast()) {
      volume_mapper->RemoveAllClippingPlanes();
      if (usable) volume_mapper->AddClippingPlane(volume_plane);
      return;
    }
    prism = usable && clip->extent == ClipExtent::Polygon;
    for (std::size_t s = 0; s < actors.size(); ++s) {
      if (!actors[s]) continue;
      vtkMapper* m = actors[s]->GetMapper();
      m->RemoveAllClippingPlanes();
      if (usable && !prism && substances[s].permeable) m->AddClippingPlane(plane);
    }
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
  if (impl_->raycast()) {
    impl_->build_raycast();
  } else {
    impl_->build_surfaces();
  }
  set_view(View::anterior(256, 256, 2.0 * impl_->volume->bounding_radius_mm() / 256.0));
}

VtkView::~VtkView() = default;

vtkRenderer* VtkView::renderer() const { return impl_->renderer; }
vtkRenderer* VtkView::cap_layer() const { return impl_->cap_layer; }
const VtkViewOptions& VtkView::options() const { return impl_->options; }
double VtkView::preparation_ms() const { return impl_->preparation_ms; }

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
  if (!impl_->raycast() || !impl_->clip) return false;
  return std::any_of(impl_->substances.begin(), impl_->substances.end(),
                     [](const Substance& s) { return s.visible && !s.permeable; });
}

bool VtkView::clip_ignores_polygon() const {
  return impl_->raycast() && impl_->clip && impl_->clip->extent == ClipExtent::Polygon;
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
  if (impl_->raycast()) {
    impl_->update_transfer_functions();
  } else {
    impl_->update_actor(index);
  }
  impl_->update_clip();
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

bool VtkView::has_geometry_depth() const { return impl_->options.method != VtkMethod::RaycastCpu; }
bool VtkView::has_geometry_normals() const {
  return impl_->options.method == VtkMethod::Surface && !impl_->options.identity_colours;
}

Frame VtkView::render_geometry() {
  Impl& m = *impl_;
  m.ensure_window();
  prepare_frame();
  const int w = m.view.width, h = m.view.height;
  const bool normals = has_geometry_normals();
  auto* gpu = vtkGPUVolumeRayCastMapper::SafeDownCast(m.volume_mapper);
  for (auto& a : m.actors) {
    if (a && normals) detail::set_normal_pass(a, true);
  }
  // The cap, unlit, shows the plane's normal facing the viewer in view coordinates
  // (x right, y up, z toward the viewer: BSR's right, -down, -forward).
  const glm::dvec3 r = m.view.right(), d = m.view.down(), f = m.view.forward();
  if (m.cap && normals) {
    glm::dvec3 n = m.cap_normal;
    if (glm::dot(n, f) > 0.0) n = -n;
    const glm::dvec3 vc(glm::dot(n, r), -glm::dot(n, d), -glm::dot(n, f));
    m.cap->GetMapper()->ScalarVisibilityOff();
    m.cap->GetProperty()->SetColor(0.5 * vc.x + 0.5, 0.5 * vc.y + 0.5, 0.5 * vc.z + 0.5);
  }
  if (gpu) gpu->RenderToImageOn();  // its depth image: the first non-transparent sample
  m.window->Render();
  Frame out = read_window(m.window);
  std::vector<float> z(static_cast<std::size_t>(w) * h, 1.0f);
  if (gpu) {
    auto image = vtkSmartPointer<vtkImageData>::New();
    gpu->GetDepthImage(image);
    vtkDataArray* a = image->GetPointData()->GetScalars();
    if (!a || a->GetNumberOfTuples() != static_cast<vtkIdType>(z.size())) {
      gpu->RenderToImageOff();
      throw Error("raycast-gpu: no depth image of the window's size");
    }
    for (std::size_t i = 0; i < z.size(); ++i) {
      z[i] = static_cast<float>(a->GetComponent(static_cast<vtkIdType>(i), 0));
    }
    gpu->RenderToImageOff();
  } else {
    m.window->GetZbufferData(0, 0, w - 1, h - 1, z.data());
  }
  for (auto& a : m.actors) {
    if (a && normals) detail::set_normal_pass(a, false);
  }
  if (m.cap && normals) m.cap->GetMapper()->ScalarVisibilityOn();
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
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const float zb = z[static_cast<std::size_t>(h - 1 - y) * w + x];  // VTK's rows bottom-up
      const std::size_t p = static_cast<std::size_t>(y) * w + x;
      if (!(zb < 1.0f)) continue;
      if (has_geometry_depth()) {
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
