// The ray cast methods (views/method_view.hpp): VTK's CPU or GPU mapper over one volume,
// the label map with a step transfer function per substance, or the intensities. A polygon
// cut is the CPU mapper's rows cast in three spans (vtkBSRPrismRayCastMapper) or the GPU
// mapper's shader (prism_cut.cpp): each cuts only the rays inside the polygon's projection.
#include <vtkBSRPrismRayCastMapper.h>
#include <vtkColorTransferFunction.h>
#include <vtkDataArray.h>
#include <vtkFixedPointVolumeRayCastMapper.h>
#include <vtkFloatArray.h>
#include <vtkGPUVolumeRayCastMapper.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkUnsignedShortArray.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include <algorithm>
#include <string>
#include <vector>

#include "bsr/error.hpp"
#include "internal/prism_cut.hpp"
#include "views/method_view.hpp"

namespace bsr::vtk::detail {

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

namespace {

// What both ray casts share: the mapper, its sampling and blend, the volume prop and its
// placement, the clip plane. The transfer functions are each method's own.
class RaycastView : public MethodView {
 public:
  RaycastView(const ViewScene& scene, bool intensity) : MethodView(scene) {
    const VtkViewOptions& o = scene.options;
    const Volume& v = scene.volume;
    if (o.method == VtkMethod::RaycastCpu && o.blend == Blend::Average) {
      throw Error("vtkFixedPointVolumeRayCastMapper has no average (X-ray) blend; use raycast-gpu");
    }
    image_ = grid_image(v, intensity);
    if (o.method == VtkMethod::RaycastCpu) {
      auto m = vtkSmartPointer<vtkBSRPrismRayCastMapper>::New();
      m->SetAutoAdjustSampleDistances(o.adaptive_sampling ? 1 : 0);
      m->SetLockSampleDistanceToInputSpacing(0);
      mapper_ = m;
    } else {
      auto m = vtkSmartPointer<vtkGPUVolumeRayCastMapper>::New();
      m->SetAutoAdjustSampleDistances(o.adaptive_sampling ? 1 : 0);
      m->SetLockSampleDistanceToInputSpacing(0);
      mapper_ = m;
    }
    mapper_->SetInputData(image_);
    scene.trap.watch(mapper_);
    switch (o.blend) {
      case Blend::Labels:
      case Blend::Composite:
        mapper_->SetBlendModeToComposite();
        break;
      case Blend::MaximumIntensity:
        mapper_->SetBlendModeToMaximumIntensity();
        break;
      case Blend::Average:
        mapper_->SetBlendModeToAverageIntensity();
        break;
    }
    const double step =
        o.sample_distance_voxels * std::min({v.spacing.x, v.spacing.y, v.spacing.z});
    if (auto* cpu = vtkFixedPointVolumeRayCastMapper::SafeDownCast(mapper_)) {
      cpu->SetSampleDistance(static_cast<float>(step));
      cpu->SetInteractiveSampleDistance(static_cast<float>(step));
    } else if (auto* gpu = vtkGPUVolumeRayCastMapper::SafeDownCast(mapper_)) {
      gpu->SetSampleDistance(static_cast<float>(step));
    }
    colours_ = vtkSmartPointer<vtkColorTransferFunction>::New();
    opacities_ = vtkSmartPointer<vtkPiecewiseFunction>::New();
    property_ = vtkSmartPointer<vtkVolumeProperty>::New();
    property_->SetColor(colours_);
    property_->SetScalarOpacity(opacities_);
    property_->SetInterpolationType(o.linear_interpolation ? VTK_LINEAR_INTERPOLATION
                                                           : VTK_NEAREST_INTERPOLATION);
    // BSR's opacity is per surface; the ray cast's per unit of depth: one voxel.
    property_->SetScalarOpacityUnitDistance(std::min({v.spacing.x, v.spacing.y, v.spacing.z}));
    prop_ = vtkSmartPointer<vtkVolume>::New();
    prop_->SetMapper(mapper_);
    prop_->SetProperty(property_);
    if (o.method == VtkMethod::RaycastCpu && !o.linear_interpolation) {
      // vtkFixedPointVolumeRayCastMapper's nearest sampling takes the voxel whose cell
      // [i, i+1) holds the sample (it floors), not the nearest voxel centre; moving the grid
      // half a voxel back puts each voxel's value over its own box, as BSR and the GPU
      // mapper have it (measured on 4-voxel tiles: 70 % of pixels agreed with BSR before).
      auto shifted = vtkSmartPointer<vtkMatrix4x4>::New();
      shifted->DeepCopy(scene.grid_matrix);
      for (int r = 0; r < 3; ++r) {
        double t = shifted->GetElement(r, 3);
        for (int c = 0; c < 3; ++c) t -= 0.5 * v.direction[c][r] * v.spacing[c];
        shifted->SetElement(r, 3, t);
      }
      prop_->SetUserMatrix(shifted);
    } else {
      prop_->SetUserMatrix(scene.grid_matrix);
    }
    if (gpu()) add_prism_cut(prop_);
    scene.renderer->AddVolume(prop_);
  }

  void cut(const ClipPolygon* clip, vtkPlane* /*plane*/, vtkPlane* volume_plane) override {
    has_clip_ = clip != nullptr;
    polygon_.clear();
    if (clip && clip->extent == ClipExtent::Polygon) polygon_ = clip->vertices;
    mapper_->RemoveAllClippingPlanes();
    if (clip) mapper_->AddClippingPlane(volume_plane);
  }

  // The polygon's projection for this frame's camera (prism_uniforms), to the mapper.
  void start_frame() override {
    const bool polygon = !polygon_.empty();
    if (!polygon && !prism_set_) return;  // whole plane, and the mapper knows it
    prism_set_ = polygon;
    const PrismUniforms u = polygon ? prism_uniforms(scene_.renderer, polygon_) : PrismUniforms{};
    if (auto* cpu = vtkBSRPrismRayCastMapper::SafeDownCast(mapper_)) {
      if (polygon) {
        cpu->SetPrism(u.on ? u.edges : 0, u.edge);
      } else {
        cpu->RemovePrism();
      }
    } else {
      set_prism_uniforms(prop_, scene_.renderer, polygon, u);
    }
  }

  // One volume, one clipping plane: it cuts every substance.
  bool cut_ignores_permeability() const override {
    return has_clip_ && std::any_of(scene_.substances.begin(), scene_.substances.end(),
                                    [](const Substance& s) { return s.visible && !s.permeable; });
  }

  // The GPU mapper's depth image (RenderToImage): the depth of its first non-transparent
  // sample. The CPU mapper's image is laid over the scene with no depth.
  bool has_depth() const override { return gpu() != nullptr; }
  void geometry_pass(bool on) override {
    if (auto* g = gpu()) g->SetRenderToImage(on ? 1 : 0);
  }
  bool depth_image(std::vector<float>& z) override {
    auto* g = gpu();
    if (!g) return false;
    auto image = vtkSmartPointer<vtkImageData>::New();
    g->GetDepthImage(image);
    vtkDataArray* a = image->GetPointData()->GetScalars();
    if (!a || a->GetNumberOfTuples() != static_cast<vtkIdType>(z.size())) {
      throw Error("raycast-gpu: no depth image of the window's size");
    }
    for (std::size_t i = 0; i < z.size(); ++i) {
      z[i] = static_cast<float>(a->GetComponent(static_cast<vtkIdType>(i), 0));
    }
    return true;
  }

 protected:
  vtkGPUVolumeRayCastMapper* gpu() const {
    return vtkGPUVolumeRayCastMapper::SafeDownCast(mapper_);
  }

  vtkSmartPointer<vtkImageData> image_;
  vtkSmartPointer<vtkVolumeMapper> mapper_;
  vtkSmartPointer<vtkColorTransferFunction> colours_;
  vtkSmartPointer<vtkPiecewiseFunction> opacities_;
  vtkSmartPointer<vtkVolumeProperty> property_;
  vtkSmartPointer<vtkVolume> prop_;
  bool has_clip_ = false;
  std::vector<glm::dvec3> polygon_;  // a polygon cut's vertices; empty: none (or whole plane)
  bool prism_set_ = false;           // the mapper was last given a polygon
};

// The label map: a step per label, flat over [label - 1/2, label + 1/2), so nearest sampling
// reads the substance's own colour and opacity; background and unlisted labels transparent.
// The steps are steps on both sides: a piecewise function ramps between its points, and a
// step from (0, 0) straight to (label - 1/2, a) would give interpolated values below
// label - 1/2 part of the opacity, which linear sampling accumulates outside the object
// (VtkSettings.Study, a 40 mm sphere at 1/1/1 mm, the GPU ray cast: linear 2.44 px too big
// with the ramps, 0.61 without, nearest 1.21; the CPU mapper's linear stays 4.95 either way,
// docs/ARCHITECTURE.md says what is known of it).
class LabelRaycast final : public RaycastView {
 public:
  explicit LabelRaycast(const ViewScene& scene) : RaycastView(scene, false) {
    update_transfer_functions();
  }
  void substance_changed(std::size_t /*index*/) override { update_transfer_functions(); }

 private:
  void update_transfer_functions() {
    if (scene_.substances.size() > kTableSubstances) {
      tabulated_transfer_functions();
    } else {
      stepped_transfer_functions();
    }
    const bool identity = scene_.options.identity_colours;
    property_->SetShade(identity ? 0 : 1);
    if (!scene_.substances.empty()) {
      // One lighting set per volume: the first substance's Table 1 terms.
      const Substance& s = scene_.substances.front();
      property_->SetAmbient(s.ambient);
      property_->SetDiffuse(s.diffuse);
      property_->SetSpecular(s.specular);
      property_->SetSpecularPower(s.specular_exponent);
    }
  }

  // VTK sorts a transfer function's points on every AddPoint, so the steps below cost the
  // square of the substance count: `bsr-viewer render --method raycast-cpu` on 40^3 voxels
  // took 1.0 s with 4,000 substances, 2.7 with 8,000, 11.4 with 16,000 and over a minute with
  // 64,000; with the tables 0.65-0.90 s from 8,000 to 64,000 (2026-12-25).
  // Above kTableSubstances each function is built from an evenly spaced table instead, sorted
  // once: kPerLabel samples a label, so a label's own value reads its colour exactly
  // (nearest sampling, the default for label maps) and a step between labels ramps over
  // 1/kPerLabel of a label, not 1/1000.
  static constexpr std::size_t kTableSubstances = 4096;
  static constexpr int kPerLabel = 8;
  void tabulated_transfer_functions() {
    const bool identity = scene_.options.identity_colours;
    int top = 0;
    for (const Substance& s : scene_.substances) top = std::max(top, static_cast<int>(s.label));
    const auto n = static_cast<std::size_t>(top + 1) * kPerLabel;
    std::vector<double> rgb(3 * n, 0.0), alpha(n, 0.0);
    for (std::size_t i = 0; i < scene_.substances.size(); ++i) {
      const Substance& s = scene_.substances[i];
      double c[3] = {s.colour.r, s.colour.g, s.colour.b};
      if (identity) VtkView::identity_colour(i, c);
      const double a = s.visible ? (identity ? 1.0 : s.opacity) : 0.0;
      for (int j = 0; j < kPerLabel; ++j) {
        const std::size_t at = static_cast<std::size_t>(s.label) * kPerLabel + j;
        for (int k = 0; k < 3; ++k) rgb[3 * at + k] = c[k];
        alpha[at] = a;
      }
    }
    // Sample m of the table lies at -1/2 + (m + 1/2) / kPerLabel.
    const double half = 0.5 / kPerLabel;
    const double x0 = -0.5 + half, x1 = top + 0.5 - half;
    colours_->BuildFunctionFromTable(x0, x1, static_cast<int>(n), rgb.data());
    opacities_->BuildFunctionFromTable(x0, x1, static_cast<int>(n), alpha.data());
  }

  void stepped_transfer_functions() {
    colours_->RemoveAllPoints();
    opacities_->RemoveAllPoints();
    opacities_->AddPoint(0.0, 0.0);
    colours_->AddRGBPoint(0.0, 0, 0, 0);
    // A step's last point, this far inside its half-open interval: the jump to the next
    // step is a thousandth of a label wide, far below what an interpolation resolves.
    constexpr double kInside = 1e-3;
    const bool identity = scene_.options.identity_colours;
    std::vector<bool> listed(65537, false);
    for (const Substance& s : scene_.substances) listed[s.label] = true;
    for (std::size_t i = 0; i < scene_.substances.size(); ++i) {
      const Substance& s = scene_.substances[i];
      double rgb[3] = {s.colour.r, s.colour.g, s.colour.b};
      if (identity) VtkView::identity_colour(i, rgb);
      const double a = s.visible ? (identity ? 1.0 : s.opacity) : 0.0;
      const double lo = s.label - 0.5, hi = s.label + 0.5 - kInside;
      for (double x : {lo, hi}) {
        colours_->AddRGBPoint(x, rgb[0], rgb[1], rgb[2]);
        opacities_->AddPoint(x, a);
      }
      // Transparent at once beyond a side no other substance's step continues.
      if (s.label == 0 || !listed[s.label - 1u]) opacities_->AddPoint(lo - kInside, 0.0);
      if (!listed[s.label + 1u]) opacities_->AddPoint(s.label + 0.5, 0.0);
    }
  }
};

// The intensities: a grey ramp over the data range, opacity rising with intensity; shaded
// for the composite blend. The substances do not enter.
class IntensityRaycast final : public RaycastView {
 public:
  explicit IntensityRaycast(const ViewScene& scene) : RaycastView(scene, true) {
    const auto [lo, hi] =
        std::minmax_element(scene.volume.intensity.begin(), scene.volume.intensity.end());
    const bool composite = scene.options.blend == Blend::Composite;
    colours_->AddRGBPoint(*lo, 0, 0, 0);
    colours_->AddRGBPoint(*hi, 1, 1, 1);
    opacities_->AddPoint(*lo, 0.0);
    opacities_->AddPoint(*hi, composite ? 0.2 : 1.0);
    property_->SetShade(composite ? 1 : 0);
  }
  void substance_changed(std::size_t /*index*/) override {}
};

}  // namespace

std::unique_ptr<MethodView> make_label_raycast(const ViewScene& scene) {
  return std::make_unique<LabelRaycast>(scene);
}

std::unique_ptr<MethodView> make_intensity_raycast(const ViewScene& scene) {
  if (!scene.volume.has_intensity()) {
    throw Error(std::string("ray cast blend '") + to_string(scene.options.blend) +
                "' needs an intensity volume; this scene has labels only");
  }
  return std::make_unique<IntensityRaycast>(scene);
}

}  // namespace bsr::vtk::detail
