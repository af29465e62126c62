// The label surfaces method (views/method_view.hpp): one actor per substance, its surface
// extracted on its own bounding box (label_surfaces.cpp), cut per substance by the plane or,
// for the paper's polygon, by the fragment shader (prism_cut.cpp).
#include <vtkActor.h>
#include <vtkMapper.h>
#include <vtkProperty.h>

#include <chrono>

#include "internal/label_surfaces.hpp"
#include "internal/normal_pass.hpp"
#include "internal/prism_cut.hpp"
#include "views/method_view.hpp"

namespace bsr::vtk::detail {

namespace {

class LabelSurfaces final : public MethodView {
 public:
  explicit LabelSurfaces(const ViewScene& scene) : MethodView(scene) {
    const auto t0 = std::chrono::steady_clock::now();
    image_ = grid_image(scene.volume, false);
    actors_ =
        extract_label_surfaces(image_, scene.volume, scene.substances, scene.options.marching_cubes,
                               scene.options.smoothing_iterations, scene.trap);
    for (std::size_t s = 0; s < actors_.size(); ++s) {
      if (!actors_[s]) continue;
      actors_[s]->SetUserMatrix(scene.grid_matrix);
      add_prism_cut(actors_[s]);
      if (!scene.options.identity_colours) add_normal_pass(actors_[s]);  // lit: it has normals
      scene.renderer->AddActor(actors_[s]);
      substance_changed(s);
    }
    preparation_ms_ =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }

  void substance_changed(std::size_t s) override {
    vtkActor* actor = actors_[s];
    if (!actor) return;
    const Substance& sub = scene_.substances[s];
    vtkProperty* p = actor->GetProperty();
    actor->SetVisibility(sub.visible ? 1 : 0);
    if (scene_.options.identity_colours) {
      double rgb[3];
      VtkView::identity_colour(s, rgb);
      p->SetColor(rgb);
      p->LightingOff();
      p->SetOpacity(1.0);
    } else {
      p->SetColor(sub.colour.r, sub.colour.g, sub.colour.b);
      p->SetOpacity(sub.opacity);
      p->SetAmbient(sub.ambient);
      p->SetDiffuse(sub.diffuse);
      p->SetSpecular(sub.specular);
      p->SetSpecularPower(sub.specular_exponent);
      p->SetInterpolationToPhong();
    }
    // Whether the plane cuts it follows its permeability.
    cut_actor(s);
  }

  void cut(const ClipPolygon* clip, vtkPlane* plane, vtkPlane* /*volume_plane*/) override {
    plane_ = clip ? plane : nullptr;
    polygon_.clear();
    if (clip && clip->extent == ClipExtent::Polygon) polygon_ = clip->vertices;
    for (std::size_t s = 0; s < actors_.size(); ++s) cut_actor(s);
  }

  // The polygon's projection for this frame's camera (prism_uniforms), to every permeable
  // substance's shader; the others are not cut.
  void start_frame() override {
    if (polygon_.empty() && !prism_set_) return;  // off, and the shaders know it
    prism_set_ = !polygon_.empty();
    const PrismUniforms u =
        polygon_.empty() ? PrismUniforms{} : prism_uniforms(scene_.renderer, polygon_);
    for (std::size_t s = 0; s < actors_.size(); ++s) {
      if (!actors_[s]) continue;
      set_prism_uniforms(actors_[s], scene_.substances[s].permeable ? u : PrismUniforms{});
    }
  }

  bool has_normals() const override { return !scene_.options.identity_colours; }
  void geometry_pass(bool on) override {
    if (!has_normals()) return;
    for (auto& a : actors_) {
      if (a) set_normal_pass(a, on);
    }
  }

 private:
  // A whole-plane cut clips the permeable substances' mappers; a polygon cut is the shader's.
  void cut_actor(std::size_t s) {
    if (!actors_[s]) return;
    vtkMapper* m = actors_[s]->GetMapper();
    m->RemoveAllClippingPlanes();
    if (plane_ && polygon_.empty() && scene_.substances[s].permeable) m->AddClippingPlane(plane_);
  }

  vtkSmartPointer<vtkImageData> image_;
  std::vector<vtkSmartPointer<vtkActor>> actors_;  // nullptr where a substance has no voxels
  vtkPlane* plane_ = nullptr;                      // VtkView's, while a clip is set
  std::vector<glm::dvec3> polygon_;                // a polygon cut's vertices; empty: none
  bool prism_set_ = false;  // the shaders were last given a polygon (turned off once it goes)
};

}  // namespace

std::unique_ptr<MethodView> make_label_surfaces(const ViewScene& scene) {
  return std::make_unique<LabelSurfaces>(scene);
}

}  // namespace bsr::vtk::detail
