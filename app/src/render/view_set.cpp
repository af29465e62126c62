// ViewSet: building the views, the model's notices, the plane and the clip, the props, the
// pointer readout. How the views render (scheduling, the camera, the VTK views' builds) is in
// view_set_render.cpp.
#include "render/view_set.hpp"

#include <vtkActor.h>
#include <vtkAnnotatedCubeActor.h>
#include <vtkAppendPolyData.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkMatrix4x4.h>
#include <vtkOrientationMarkerWidget.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkTransform.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "bsr/error.hpp"
#include "bsr_vtk/camera_sync.hpp"
#include "bsr_vtk/model_loader.hpp"
#include "vtkBSRImageActor.h"
#include "vtkBSRInteractorStyle.h"
#include "vtkBSRPlaneWidget.h"

namespace bsr::app {

namespace {

// L/R/A/P/S/I on the faces of a cube, in the LPS world every reader converts to: +x is the
// patient's left, +y posterior, +z superior.
vtkSmartPointer<vtkAnnotatedCubeActor> orientation_cube() {
  auto cube = vtkSmartPointer<vtkAnnotatedCubeActor>::New();
  cube->SetXPlusFaceText("L");
  cube->SetXMinusFaceText("R");
  cube->SetYPlusFaceText("P");
  cube->SetYMinusFaceText("A");
  cube->SetZPlusFaceText("S");
  cube->SetZMinusFaceText("I");
  cube->SetFaceTextScale(0.6);
  cube->GetCubeProperty()->SetColor(0.25, 0.3, 0.4);
  return cube;
}

// A VTK observer that calls a member of the view set.
template <void (ViewSet::*Member)()>
vtkSmartPointer<vtkCallbackCommand> call(ViewSet* self) {
  auto c = vtkSmartPointer<vtkCallbackCommand>::New();
  c->SetClientData(self);
  c->SetCallback(
      [](vtkObject*, unsigned long, void* s, void*) { (static_cast<ViewSet*>(s)->*Member)(); });
  return c;
}

}  // namespace

ViewSet::ViewSet(SceneModel& model, std::shared_ptr<bsr::Renderer> bsr, Windows windows,
                 ViewHost& host, VtkViews given, const std::string& resource_dir)
    : model_(model),
      host_(host),
      bsr_(std::move(bsr)),
      windows_(std::move(windows)),
      resource_dir_(resource_dir) {
  if (!bsr_) throw Error("viewer: no BSR renderer");
  for (const auto& w : windows_) {
    if (!w || !w->GetInteractor()) throw Error("viewer: a view has no window or interactor");
  }
  const Volume& volume = model_.volume();
  camera_ = vtkSmartPointer<vtkCamera>::New();
  vtk::apply_view(
      camera_, volume,
      View::anterior(512, 512, 2.0 * volume.bounding_radius_mm() / 512.0).orbited(30.0, 20.0));
  build_views();
  build_props();
  build_measurements();
  model_listener_ = model_.subscribe([this](const Change& c) { on_model_changed(c); });
  for (ViewId v : {ViewId::Raycast, ViewId::Surface}) {
    if (given[index(v)]) {
      swap_view(v, std::move(given[index(v)]));
    } else {
      rebuild_view(v, model_.view_options(v));
    }
  }
  pull_camera();
  show_plane(false);
}

ViewSet::~ViewSet() {
  *alive_ = false;
  model_.unsubscribe(model_listener_);
  host_.stop_idle_timer();
  for (auto& p : planes_) {
    if (p) p->Off();
  }
  for (auto& m : markers_) {
    if (m) m->SetEnabled(0);
  }
}

void ViewSet::build_views() {
  bsr_renderer_ = vtkSmartPointer<vtkRenderer>::New();
  bsr_actor_ = vtkSmartPointer<vtkBSRImageActor>::New();
  double bounds[6];
  vtk::world_bounds(model_.volume(), bounds);
  // BSR renders itself from the camera as its window draws (vtkBSRImageActor.h); a view it
  // refuses is an ErrorEvent, shown as a message.
  bsr_actor_->SetBsrRenderer(bsr_);
  auto bsr_error = vtkSmartPointer<vtkCallbackCommand>::New();
  bsr_error->SetClientData(this);
  bsr_error->SetCallback([](vtkObject*, unsigned long, void* self, void* text) {
    static_cast<ViewSet*>(self)->host_.message(
        std::string("BSR: ") + static_cast<const char*>(text), 8000);
  });
  bsr_actor_->AddObserver(vtkCommand::ErrorEvent, bsr_error);
  bsr_renderer_->AddViewProp(bsr_actor_);
  vtkRenderer* renderers[kViewCount] = {bsr_renderer_, nullptr, nullptr};
  for (std::size_t v : {index(ViewId::Raycast), index(ViewId::Surface)}) {
    placeholders_[v] = vtkSmartPointer<vtkRenderer>::New();
    renderers[v] = placeholders_[v];
  }
  auto camera_observer = vtkSmartPointer<vtkCallbackCommand>::New();
  camera_observer->SetClientData(this);
  camera_observer->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
    static_cast<ViewSet*>(self)->schedule_render(true);
  });
  camera_->AddObserver(vtkCommand::ModifiedEvent, camera_observer);
  for (std::size_t i = 0; i < kViewCount; ++i) {
    renderers[i]->SetActiveCamera(camera_);
    renderers[i]->SetBackground(0, 0, 0);
    windows_[i]->AddRenderer(renderers[i]);
    styles_[i] = vtkSmartPointer<vtkBSRInteractorStyle>::New();
    windows_[i]->GetInteractor()->SetInteractorStyle(styles_[i]);
    styles_[i]->AddObserver(vtkBSRInteractorStyle::FitCameraEvent,
                            call<&ViewSet::fit_camera>(this));
    // A camera drag (rotate, pan, zoom, spin) is an interaction: BSR follows every step and
    // the VTK views wait for a pause or the release (schedule_render).
    auto interaction = vtkSmartPointer<vtkCallbackCommand>::New();
    interaction->SetClientData(this);
    interaction->SetCallback([](vtkObject*, unsigned long event, void* self, void*) {
      auto* s = static_cast<ViewSet*>(self);
      if (event == vtkCommand::StartInteractionEvent) {
        ++s->interactions_;
      } else if (s->interactions_ > 0) {
        --s->interactions_;
        s->schedule_render();  // the release: every view catches up
      }
    });
    styles_[i]->AddObserver(vtkCommand::StartInteractionEvent, interaction);
    styles_[i]->AddObserver(vtkCommand::EndInteractionEvent, interaction);

    // The widget's outline and handles draw in a layer over everything: the outline lies in
    // the cut's plane, where the cap (a layer of its own, vtk_view.hpp) won the depth tie with
    // its lines, and at the polygon's edge the ray cast composited the uncut volume over them
    // (ViewSet.ThePlanesOutlineShowsOverTheCutInEveryView, a rectangle inside the head's
    // section: 6 of 24 samples of the outline seen in the ray cast, 19 in the surfaces and in
    // BSR before). A clinician grabs the plane by its outline, so it shows through the head.
    widget_layers_[i] = vtkSmartPointer<vtkRenderer>::New();
    widget_layers_[i]->SetLayer(kWidgetLayer);
    widget_layers_[i]->SetInteractive(0);  // the styles keep the view's renderer
    widget_layers_[i]->SetActiveCamera(camera_);
    windows_[i]->SetNumberOfLayers(kWidgetLayer + 1);
    windows_[i]->AddRenderer(widget_layers_[i]);
    // The camera has every drag but those aimed at the plane's handles and arrows, or made
    // with Shift held (vtkBSRPlaneWidget.h).
    planes_[i] = vtkSmartPointer<vtkBSRPlaneWidget>::New();
    planes_[i]->SetInteractor(windows_[i]->GetInteractor());
    planes_[i]->SetRepresentationToOutline();
    planes_[i]->PlaceWidget(bounds);
    auto plane_observer = vtkSmartPointer<vtkCallbackCommand>::New();
    plane_observer->SetClientData(this);
    plane_observer->SetCallback([](vtkObject* caller, unsigned long event, void* self, void*) {
      auto* s = static_cast<ViewSet*>(self);
      for (std::size_t k = 0; k < kViewCount; ++k) {
        if (s->planes_[k] == caller) s->on_plane_moved(k, event == vtkCommand::EndInteractionEvent);
      }
    });
    planes_[i]->AddObserver(vtkCommand::InteractionEvent, plane_observer);
    planes_[i]->AddObserver(vtkCommand::EndInteractionEvent, plane_observer);

    markers_[i] = vtkSmartPointer<vtkOrientationMarkerWidget>::New();
    markers_[i]->SetOrientationMarker(orientation_cube());
    markers_[i]->SetInteractor(windows_[i]->GetInteractor());
    markers_[i]->SetViewport(0.0, 0.0, 0.18, 0.18);
    markers_[i]->KeyPressActivationOff();  // its "i" would hide one view's cube alone
  }
  // Whoever rendered the BSR window (the view set, or an interactor style during a drag), its
  // figures are taken once it is done.
  windows_[index(ViewId::Bsr)]->AddObserver(vtkCommand::EndEvent,
                                            call<&ViewSet::take_bsr_work>(this));
  // Pointing at the BSR view says what is there.
  windows_[index(ViewId::Bsr)]->GetInteractor()->AddObserver(vtkCommand::MouseMoveEvent,
                                                             call<&ViewSet::on_mouse_move>(this));
  // A click on a surface in the BSR view (press and release in one place, no drag) moves the
  // slices' crosshair to the voxel there. Passive observers: they hear every press and
  // release, also those a style or a widget takes for itself (GrabFocus), and take nothing.
  vtkRenderWindowInteractor* bsr_interactor = windows_[index(ViewId::Bsr)]->GetInteractor();
  for (const auto& [event, observer] :
       {std::pair{vtkCommand::LeftButtonPressEvent, call<&ViewSet::on_left_press>(this)},
        std::pair{vtkCommand::LeftButtonReleaseEvent, call<&ViewSet::on_left_release>(this)}}) {
    observer->PassiveObserverOn();
    bsr_interactor->AddObserver(event, observer);
  }
}

void ViewSet::enable_widgets() {
  if (widgets_enabled_) return;
  for (const auto& w : windows_) {
    if (!w->GetInteractor()->GetInitialized()) return;
  }
  for (std::size_t i = 0; i < kViewCount; ++i) {
    markers_[i]->SetEnabled(1);
    markers_[i]->InteractiveOff();
  }
  widgets_enabled_ = true;
  show_plane_widgets();
}

void ViewSet::show_plane_widgets() {
  for (std::size_t i = 0; i < kViewCount; ++i) {
    if (!model_.clip_enabled()) {
      planes_[i]->SetEnabled(0);
      continue;
    }
    // A vtkPlaneWidget that is disabled forgets its renderer, and enabled without one takes
    // whichever the pointer last poked (the view's, or the orientation cube's): its layer,
    // each time.
    planes_[i]->SetCurrentRenderer(widget_layers_[i]);
    planes_[i]->SetEnabled(1);
  }
}

void ViewSet::build_props() {
  const char* const files[kShownPropCount] = {"stereotactic_frame.vtp", "wand.vtp"};
  const double colours[kShownPropCount][3] = {{0.6, 0.65, 0.75}, {0.2, 0.85, 0.3}};
  const Volume& v = model_.volume();
  const glm::dvec3 c = v.center_world();
  const double r = v.bounding_radius_mm();
  // Where the props start until a tracker moves them: the frame's ring below the centre,
  // the wand's tip outside the volume, anterior-left-superior, pointing at the centre.
  auto frame = vtkSmartPointer<vtkTransform>::New();
  frame->Translate(c.x, c.y, c.z - 0.3 * r);
  auto wand = vtkSmartPointer<vtkTransform>::New();
  const glm::dvec3 d = glm::normalize(glm::dvec3(1.0, -1.0, 1.0));
  const glm::dvec3 tip = c + 0.9 * r * d;
  wand->Translate(tip.x, tip.y, tip.z);
  // Turn +z (the shaft, away from the tip) onto d: about z x d by the angle between them.
  const glm::dvec3 axis = glm::cross(glm::dvec3(0, 0, 1), d);
  wand->RotateWXYZ(glm::degrees(std::acos(d.z)), axis.x, axis.y, axis.z);
  model_.set_prop_pose(ShownProp::Frame, vtk::to_glm(frame->GetMatrix()));
  model_.set_prop_pose(ShownProp::Wand, vtk::to_glm(wand->GetMatrix()));
  for (std::size_t p = 0; p < kShownPropCount; ++p) {
    vtkSmartPointer<vtkPolyData> polys;
    try {
      polys = vtk::load_model(resource_dir_ + "/models/" + files[p]);
    } catch (const Error& e) {
      host_.message(e.what(), 8000);  // the viewer works without its props
      continue;
    }
    for (std::size_t i = 0; i < kViewCount; ++i) {
      auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
      mapper->SetInputData(polys);
      auto actor = vtkSmartPointer<vtkActor>::New();
      actor->SetMapper(mapper);
      actor->GetProperty()->SetColor(colours[p][0], colours[p][1], colours[p][2]);
      actor->GetProperty()->SetSpecular(0.3);
      view_renderer(static_cast<ViewId>(i))->AddActor(actor);
      props_[p][i] = actor;
    }
  }
  show_props();
}

// The model's prop visibility and poses onto every view's actors.
void ViewSet::show_props() {
  for (std::size_t p = 0; p < kShownPropCount; ++p) {
    const auto prop = static_cast<ShownProp>(p);
    const vtkSmartPointer<vtkMatrix4x4> m = vtk::to_vtk_matrix(model_.prop_pose(prop));
    for (auto& a : props_[p]) {
      if (!a) continue;
      a->SetUserMatrix(m);
      a->SetVisibility(model_.prop_visible(prop) ? 1 : 0);
    }
  }
}

// The model's rectangle onto every plane widget, BSR's clip and the VTK views' clip planes.
void ViewSet::show_plane(bool dragging) {
  const PlaneRect& p = model_.plane();
  syncing_plane_ = true;
  for (auto& w : planes_) {
    w->SetOrigin(p.origin.x, p.origin.y, p.origin.z);
    w->SetPoint1(p.point1.x, p.point1.y, p.point1.z);
    w->SetPoint2(p.point2.x, p.point2.y, p.point2.z);
    w->UpdatePlacement();
  }
  syncing_plane_ = false;
  apply_clip(!dragging);
}

void ViewSet::on_plane_moved(std::size_t source, bool released) {
  if (syncing_plane_) return;
  double o[3], p1[3], p2[3];
  planes_[source]->GetOrigin(o);
  planes_[source]->GetPoint1(p1);
  planes_[source]->GetPoint2(p2);
  try {
    model_.set_plane({{o[0], o[1], o[2]}, {p1[0], p1[1], p1[2]}, {p2[0], p2[1], p2[2]}}, !released);
  } catch (const Error& e) {
    host_.message(e.what(), 8000);  // e.g. a corner dragged onto another: the widgets go back
    show_plane(false);
  }
}

void ViewSet::on_model_changed(const Change& change) {
  if (change.has(kSubstancesChanged)) {
    for (std::size_t i : change.substances) {
      const Substance& s = model_.substances()[i];
      bsr_->set_substance(i, s);
      for (auto& view : vtk_views_) {
        if (view) view->set_substance(i, s);
      }
    }
  }
  if (change.has(kClipChanged) && widgets_enabled_) show_plane_widgets();
  if (change.has(kPropsChanged)) show_props();
  if (change.has(kMeasurementsChanged)) show_measurements();
  if (change.has(kPointerModeChanged)) ruler_pending_.reset();
  if (change.has(kViewOptionsChanged)) {
    for (ViewId v : {ViewId::Raycast, ViewId::Surface}) {
      if (change.view && *change.view != v) continue;
      const vtk::VtkViewOptions& wanted = model_.view_options(v);
      // A session that changes one view's options leaves the other view as it is.
      const std::size_t i = index(v);
      if (vtk_views_[i] && rebuilds_pending_[i] == 0 &&
          same_view_options(vtk_views_[i]->options(), wanted)) {
        continue;
      }
      rebuild_view(v, wanted);
    }
  }
  if (change.has(kCameraChanged) && !syncing_camera_) push_camera();
  if (change.has(kPlaneChanged) || change.has(kClipChanged) || change.has(kViewsChanged) ||
      change.has(kLayoutChanged)) {
    show_plane(change.dragging);
  }
  // The crosshair, the slices' window/level and label fill and the pointer's mode are the
  // slices' and the pointer's: the views draw nothing of them, and render nothing for them.
  constexpr unsigned kNotDrawn =
      kCrosshairChanged | kWindowLevelChanged | kSliceFillChanged | kPointerModeChanged;
  if ((change.what & ~kNotDrawn) == 0) return;
  if (change.has(kPlaneChanged) && change.dragging) {
    render_drag_step();
    return;
  }
  // A camera pulled from VTK is rendered by whoever pulled it.
  if (change.what == kCameraChanged && syncing_camera_) return;
  schedule_render();
}

std::optional<ClipPolygon> ViewSet::model_clip() const {
  if (!model_.clip_enabled()) return std::nullopt;
  const PlaneRect& p = model_.plane();
  ClipPolygon clip = ClipPolygon::from_plane_widget(p.origin, p.point1, p.point2);
  clip.extent = model_.cut_extent();
  return clip;
}

void ViewSet::apply_clip(bool with_caps) {
  bsr_->set_clip(model_clip());
  apply_vtk_clip(with_caps);
}

void ViewSet::apply_vtk_clip(bool with_caps) {
  const std::optional<ClipPolygon> clip = model_clip();
  // A hidden view skips this; it takes the clip when it is shown again.
  for (std::size_t v : {index(ViewId::Raycast), index(ViewId::Surface)}) {
    if (vtk_views_[v] && visible(v)) vtk_views_[v]->set_clip(clip, with_caps);
  }
  // A drag step leaves the caps off (building one costs a VTK view more than its frame);
  // whatever renders the VTK views next builds them (render_vtk_views).
  caps_stale_ = !with_caps && clip.has_value();
}

void ViewSet::set_plane_locked(bool locked) {
  plane_locked_ = locked;
  for (auto& p : planes_) p->SetLocked(locked);
}

std::optional<ViewSet::Pick> ViewSet::pick(int x, int y) const {
  const Frame* frame = bsr_actor_->GetFrame();
  if (!frame) return std::nullopt;
  const Frame& f = *frame;
  if (x < 0 || y < 0 || x >= f.width || y >= f.height) return std::nullopt;
  const std::size_t i =
      static_cast<std::size_t>(y) * static_cast<std::size_t>(f.width) + static_cast<std::size_t>(x);
  if (f.substance[i] < 0 || f.voxel[i] < 0) return std::nullopt;
  const Volume& v = model_.volume();
  const std::int64_t voxel = f.voxel[i];
  // The linear index's digits, x fastest (integer division on purpose).
  const std::int64_t vi = voxel % v.dims[0];
  const std::int64_t vj = (voxel / v.dims[0]) % v.dims[1];
  const std::int64_t vk = voxel / (v.dims[0] * v.dims[1]);
  const glm::dvec3 ijk(static_cast<double>(vi), static_cast<double>(vj), static_cast<double>(vk));
  Pick out{static_cast<std::size_t>(f.substance[i]), voxel, v.index_to_world(ijk),
           v.index_to_world(ijk)};
  // The surface point: eqs. 1-4 inverted for the pixel's centre at BSR's depth, x = c +
  // R^T ((q - c_V) r_V, depth) (the view the frame was made with; pixel centres at + 0.5).
  const View& view = bsr_->view();
  const float depth =
      f.depth_mm.size() == f.pixel_count() ? f.depth_mm[i] : std::numeric_limits<float>::infinity();
  if (view.width == f.width && view.height == f.height && std::isfinite(depth)) {
    const glm::dvec2 cv = glm::dvec2(0.5 * view.width, 0.5 * view.height) + view.pan_px;
    out.surface = v.center_world() + glm::transpose(view.rotation) *
                                         glm::dvec3((x + 0.5 - cv.x) * view.pixel_mm,
                                                    (y + 0.5 - cv.y) * view.pixel_mm, depth);
  }
  return out;
}

std::optional<ViewSet::Pick> ViewSet::pick_at_event() const {
  vtkRenderWindow* w = windows_[index(ViewId::Bsr)];
  int pos[2];
  w->GetInteractor()->GetEventPosition(pos);
  const int* size = w->GetSize();
  const Frame* frame = bsr_actor_->GetFrame();
  if (!frame || frame->width != size[0] || frame->height != size[1]) return std::nullopt;
  return pick(pos[0], size[1] - 1 - pos[1]);  // VTK's y is up
}

void ViewSet::on_left_press() {
  windows_[index(ViewId::Bsr)]->GetInteractor()->GetEventPosition(press_at_.data());
}

void ViewSet::on_left_release() {
  std::array<int, 2> at{};
  windows_[index(ViewId::Bsr)]->GetInteractor()->GetEventPosition(at.data());
  if (std::abs(at[0] - press_at_[0]) > 2 || std::abs(at[1] - press_at_[1]) > 2) return;  // a drag
  const std::optional<Pick> p = pick_at_event();
  if (!p) return;  // the background
  switch (model_.pointer_mode()) {
    case PointerMode::Crosshair:
      model_.set_crosshair(p->world);
      break;
    case PointerMode::Fiducial:
      model_.add_fiducial(p->surface);
      break;
    case PointerMode::Ruler:
      // Two clicks on surfaces: the first end, then the second (a second click on the same
      // voxel keeps waiting for another).
      if (!ruler_pending_) {
        ruler_pending_ = p->surface;
      } else if (p->surface != *ruler_pending_) {
        const Ruler r{*ruler_pending_, p->surface};
        ruler_pending_.reset();
        model_.add_ruler(r);
      }
      break;
  }
}

void ViewSet::build_measurements() {
  ruler_lines_ = vtkSmartPointer<vtkPolyData>::New();
  fiducial_spheres_ = vtkSmartPointer<vtkPolyData>::New();
  const double colours[2][3] = {{0.95, 0.95, 0.25}, {1.0, 0.35, 0.86}};
  vtkPolyData* data[2] = {ruler_lines_, fiducial_spheres_};
  for (std::size_t m = 0; m < 2; ++m) {
    for (std::size_t i = 0; i < kViewCount; ++i) {
      auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
      mapper->SetInputData(data[m]);
      auto actor = vtkSmartPointer<vtkActor>::New();
      actor->SetMapper(mapper);
      actor->GetProperty()->SetColor(colours[m][0], colours[m][1], colours[m][2]);
      actor->GetProperty()->SetLineWidth(3.0f);
      actor->GetProperty()->LightingOff();  // marks, not surfaces: one flat colour
      actor->PickableOff();
      view_renderer(static_cast<ViewId>(i))->AddActor(actor);
      measurement_actors_[m][i] = actor;
    }
  }
  show_measurements();
}

void ViewSet::show_measurements() {
  // Rulers: one line each.
  auto points = vtkSmartPointer<vtkPoints>::New();
  auto lines = vtkSmartPointer<vtkCellArray>::New();
  for (const Ruler& r : model_.rulers()) {
    const vtkIdType a = points->InsertNextPoint(r.a.x, r.a.y, r.a.z);
    const vtkIdType b = points->InsertNextPoint(r.b.x, r.b.y, r.b.z);
    const vtkIdType ends[2] = {a, b};
    lines->InsertNextCell(2, ends);
  }
  ruler_lines_->SetPoints(points);
  ruler_lines_->SetLines(lines);
  ruler_lines_->Modified();
  // Fiducials: a sphere each, twice the largest voxel spacing across.
  const Volume& v = model_.volume();
  const double radius = std::max({v.spacing.x, v.spacing.y, v.spacing.z});
  auto append = vtkSmartPointer<vtkAppendPolyData>::New();
  for (const Fiducial& f : model_.fiducials()) {
    auto sphere = vtkSmartPointer<vtkSphereSource>::New();
    sphere->SetCenter(f.at.x, f.at.y, f.at.z);
    sphere->SetRadius(radius);
    sphere->SetThetaResolution(12);
    sphere->SetPhiResolution(8);
    append->AddInputConnection(sphere->GetOutputPort());
  }
  if (model_.fiducials().empty()) {
    fiducial_spheres_->Initialize();
  } else {
    append->Update();
    fiducial_spheres_->DeepCopy(append->GetOutput());
  }
  fiducial_spheres_->Modified();
}

std::string ViewSet::describe_pixel(int x, int y) const {
  const std::optional<Pick> picked = pick(x, y);
  if (!picked) return {};
  const std::size_t s = picked->substance;
  const std::int64_t voxel = picked->voxel;
  const Volume& v = model_.volume();
  const std::int64_t vi = voxel % v.dims[0];
  const std::int64_t vj = (voxel / v.dims[0]) % v.dims[1];
  const std::int64_t vk = voxel / (v.dims[0] * v.dims[1]);
  const glm::dvec3 p = v.index_to_world(glm::dvec3(vi, vj, vk));
  const Substance& sub = model_.substances()[s];
  char where[160];
  std::snprintf(where, sizeof where,
                " (label %u)  voxel %lld %lld %lld  at %.1f, %.1f, %.1f mm (LPS)",
                static_cast<unsigned>(sub.label), static_cast<long long>(vi),
                static_cast<long long>(vj), static_cast<long long>(vk), p.x, p.y, p.z);
  std::string text = sub.name + where;
  if (v.has_intensity()) {
    char value[48];
    std::snprintf(value, sizeof value, "  intensity %g",
                  static_cast<double>(v.intensity[static_cast<std::size_t>(voxel)]));
    text += value;
  }
  return text;
}

void ViewSet::on_mouse_move() {
  vtkRenderWindow* w = windows_[index(ViewId::Bsr)];
  int pos[2];
  w->GetInteractor()->GetEventPosition(pos);
  const int* size = w->GetSize();
  const Frame* frame = bsr_actor_->GetFrame();
  if (!frame || frame->width != size[0] || frame->height != size[1]) return;  // another size
  const std::string text = describe_pixel(pos[0], size[1] - 1 - pos[1]);      // VTK's y is up
  readout_ = text.empty() ? std::string("pointer: background") : "pointer: " + text;
  host_.status_changed();
}

const Frame& ViewSet::bsr_frame() const {
  static const Frame kNone;
  const Frame* frame = bsr_actor_->GetFrame();
  return frame ? *frame : kNone;
}
vtkCamera* ViewSet::camera() const { return camera_; }
vtkPlaneWidget* ViewSet::plane_widget(ViewId view) const { return planes_[index(view)]; }
vtkRenderWindow* ViewSet::render_window(ViewId view) const { return windows_[index(view)]; }
vtkRenderer* ViewSet::view_renderer(ViewId view) const {
  if (view == ViewId::Bsr) return bsr_renderer_.Get();
  const std::size_t i = index(view);
  return vtk_views_[i] ? vtk_views_[i]->renderer() : placeholders_[i].Get();
}

}  // namespace bsr::app
