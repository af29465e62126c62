// The scene model (app/src/model/scene_model.hpp): the one owner of the window's state. Each
// setter validates before it changes anything, says once what changed and nothing when the
// value is the one held; a session goes out and back whole, the views' options with it; a
// refused session changes nothing; `modified` is what closing the window asks about.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "bsr/error.hpp"
#include "bsr_io/file_gate.hpp"
#include "bsr_phantom/phantom.hpp"
#include "model/ortho_slices.hpp"
#include "model/scene_model.hpp"
#include "preset.hpp"
#include "session.hpp"

namespace bsr::app {
namespace {

SceneModel small_head() {
  const std::int64_t dims[3] = {24, 28, 26};
  phantom::Scene scene = phantom::make_head_scene(dims, glm::dvec3(4.0));
  SceneOptions source;
  source.phantom = true;
  return SceneModel(scene.volume, scene.substances, source, "phantom");
}

struct Recorder {
  std::vector<Change> changes;
  SceneModel::Listener listener() {
    return [this](const Change& c) { changes.push_back(c); };
  }
};

TEST(SceneModel, ASubstanceEditIsValidatedThenSaidOnce) {
  SceneModel model = small_head();
  Recorder r;
  model.subscribe(r.listener());
  EXPECT_FALSE(model.modified());

  Substance s = model.substances()[2];
  s.opacity = 0.4f;
  model.set_substance(2, s);
  ASSERT_EQ(r.changes.size(), 1u);
  EXPECT_TRUE(r.changes[0].has(kSubstancesChanged));
  EXPECT_EQ(r.changes[0].substances, std::vector<std::size_t>{2});
  EXPECT_EQ(model.substances()[2].opacity, 0.4f);
  EXPECT_TRUE(model.modified());

  // The value it holds: no notice.
  model.set_substance(2, s);
  EXPECT_EQ(r.changes.size(), 1u);

  // Refused: an opacity above 1, a label that is not this substance's, an index past the end.
  Substance bad = s;
  bad.opacity = 2.5f;
  EXPECT_THROW(model.set_substance(2, bad), Error);
  Substance relabelled = s;
  relabelled.label = static_cast<std::uint16_t>(s.label + 100);
  EXPECT_THROW(model.set_substance(2, relabelled), Error);
  EXPECT_THROW(model.set_substance(model.substances().size(), s), Error);
  EXPECT_EQ(model.substances()[2].opacity, 0.4f);
  EXPECT_EQ(r.changes.size(), 1u);

  // Several at once: one notice naming them in order; one bad value refuses all of them.
  Substance a = model.substances()[3], b = model.substances()[1];
  a.ambient = b.ambient = 0.3f;
  model.set_substances({3, 1}, {a, b});
  ASSERT_EQ(r.changes.size(), 2u);
  EXPECT_EQ(r.changes[1].substances, (std::vector<std::size_t>{1, 3}));
  Substance c = model.substances()[4];
  c.ambient = 0.2f;
  EXPECT_THROW(model.set_substances({4, 2}, {c, bad}), Error);
  EXPECT_NE(model.substances()[4].ambient, 0.2f);
}

TEST(SceneModel, PlaneClipViewsAndOptionsNotifyWhatChanged) {
  SceneModel model = small_head();
  Recorder r;
  model.subscribe(r.listener());
  PlaneRect p = model.plane();
  p.origin.y += 3.0;
  p.point1.y += 3.0;
  p.point2.y += 3.0;
  model.set_plane(p, true);
  ASSERT_EQ(r.changes.size(), 1u);
  EXPECT_TRUE(r.changes[0].has(kPlaneChanged));
  EXPECT_TRUE(r.changes[0].dragging);
  model.set_plane(p, true);  // the same step again: nothing
  EXPECT_EQ(r.changes.size(), 1u);
  model.set_plane(p, false);  // the drag's end, even at the same place: the caps need it
  ASSERT_EQ(r.changes.size(), 2u);
  EXPECT_FALSE(r.changes[1].dragging);

  PlaneRect flat = p;
  flat.point2 = flat.origin + 2.0 * (flat.point1 - flat.origin);
  EXPECT_THROW(model.set_plane(flat), Error);
  PlaneRect nan = p;
  nan.origin.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(model.set_plane(nan), Error);
  EXPECT_TRUE(model.plane() == p);

  model.set_clip_enabled(false);
  EXPECT_TRUE(r.changes.back().has(kClipChanged));
  // The cut's extent opens as the whole plane; a change is one clip notice, a repeat none.
  EXPECT_TRUE(model.cut_extent() == ClipExtent::WholePlane);
  const std::size_t before = r.changes.size();
  model.set_cut_extent(ClipExtent::Polygon);
  model.set_cut_extent(ClipExtent::Polygon);
  ASSERT_EQ(r.changes.size(), before + 1);
  EXPECT_TRUE(r.changes.back().what == kClipChanged);
  model.set_view_visible(ViewId::Surface, false);
  EXPECT_TRUE(r.changes.back().has(kViewsChanged));
  EXPECT_FALSE(model.view_visible(ViewId::Surface));

  vtk::VtkViewOptions o = model.view_options(ViewId::Raycast);
  o.sample_distance_voxels = 1.5;
  model.set_view_options(ViewId::Raycast, o);
  EXPECT_TRUE(r.changes.back().has(kViewOptionsChanged));
  EXPECT_TRUE(r.changes.back().view == ViewId::Raycast);
  o.method = vtk::VtkMethod::Surface;  // the ray cast view cannot show surfaces
  EXPECT_THROW(model.set_view_options(ViewId::Raycast, o), Error);
  EXPECT_THROW(model.view_options(ViewId::Bsr), Error);
  EXPECT_EQ(r.changes.size(), 6u);  // plane, drag end, clip, cut extent, views, options
}

TEST(SceneModel, TheCameraIsNotAnEditButIsChecked) {
  SceneModel model = small_head();
  CameraState c;
  c.position = {0, -400, 0};
  c.parallel_scale = 80;
  model.set_camera(c);
  EXPECT_FALSE(model.modified());  // looking around is not something to save
  ASSERT_TRUE(model.camera().has_value());
  CameraState along = c;
  along.view_up = {0, 1, 0};  // along the direction of view
  EXPECT_THROW(model.set_camera(along), Error);
  CameraState zero = c;
  zero.parallel_scale = 0.0;
  EXPECT_THROW(model.set_camera(zero), Error);
  EXPECT_TRUE(*model.camera() == c);
}

TEST(SceneModel, ASessionGoesOutAndBackWholeThroughAFile) {
  SceneModel model = small_head();
  CameraState cam;
  cam.position = {10, -300, 20};
  cam.focal_point = {1, 2, 3};
  cam.parallel_scale = 55;
  model.set_camera(cam);
  Substance s = model.substances()[1];
  s.colour = {0.1f, 0.2f, 0.3f};
  s.character = SurfaceCharacter::Smooth;
  s.permeable = false;
  model.set_substance(1, s);
  PlaneRect p = model.plane();
  p.point1.z += 5.0;
  model.set_plane(p);
  model.set_clip_enabled(false);
  model.set_cut_extent(ClipExtent::Polygon);
  model.set_view_visible(ViewId::Raycast, false);
  vtk::VtkViewOptions ro = model.view_options(ViewId::Raycast);
  ro.method = vtk::VtkMethod::RaycastGpu;
  ro.blend = vtk::Blend::MaximumIntensity;
  ro.sample_distance_voxels = 0.75;
  ro.linear_interpolation = true;
  model.set_view_options(ViewId::Raycast, ro);
  vtk::VtkViewOptions so = model.view_options(ViewId::Surface);
  so.marching_cubes = true;
  so.smoothing_iterations = 20;
  model.set_view_options(ViewId::Surface, so);
  model.set_window_level({0.25, 0.6});

  const auto path = std::filesystem::temp_directory_path() / "bsr_scene_model_session.json";
  save_session(model.to_session(), path.string());
  const Session loaded = load_session(path.string());
  std::filesystem::remove(path);

  SceneModel other = small_head();
  Recorder r;
  other.subscribe(r.listener());
  other.apply_session(loaded);
  ASSERT_EQ(r.changes.size(), 1u);  // one notice for all of it
  const Change& c = r.changes[0];
  EXPECT_TRUE(c.has(kSubstancesChanged) && c.has(kPlaneChanged) && c.has(kClipChanged) &&
              c.has(kViewsChanged) && c.has(kCameraChanged) && c.has(kViewOptionsChanged) &&
              c.has(kWindowLevelChanged));
  EXPECT_TRUE(other.window_level() == (WindowLevel{0.25, 0.6}));
  EXPECT_EQ(c.substances, std::vector<std::size_t>{1});
  EXPECT_FALSE(other.modified());  // what was opened is what is saved
  EXPECT_TRUE(other.substances()[1].colour == s.colour);
  EXPECT_TRUE(other.substances()[1].character == SurfaceCharacter::Smooth);
  EXPECT_FALSE(other.substances()[1].permeable);
  EXPECT_TRUE(other.plane() == p);
  EXPECT_FALSE(other.clip_enabled());
  EXPECT_TRUE(other.cut_extent() == ClipExtent::Polygon);
  EXPECT_FALSE(other.view_visible(ViewId::Raycast));
  EXPECT_TRUE(*other.camera() == cam);
  const vtk::VtkViewOptions& ro2 = other.view_options(ViewId::Raycast);
  EXPECT_TRUE(ro2.method == vtk::VtkMethod::RaycastGpu);
  EXPECT_TRUE(ro2.blend == vtk::Blend::MaximumIntensity);
  EXPECT_EQ(ro2.sample_distance_voxels, 0.75);
  EXPECT_TRUE(ro2.linear_interpolation);
  EXPECT_TRUE(ro2.adaptive_sampling);  // the window's own, not the session's
  EXPECT_TRUE(other.view_options(ViewId::Surface).marching_cubes);
  EXPECT_EQ(other.view_options(ViewId::Surface).smoothing_iterations, 20);
}

// File names are bytes on Linux and JSON strings UTF-8: a label map named in Latin-1 made
// every save of the session fail (nlohmann-json refuses such bytes, 2026-12-25). Such names
// are kept whole as {"bytes": HEX}; UTF-8 ones stay strings, as before.
TEST(SceneModel, FileNamesThatAreNotUtf8GoOutAndBackWhole) {
  SceneModel model = small_head();
  model.set_camera(model.standard_camera(StandardView::Anterior));  // a session needs one
  Session s = model.to_session();
  s.scene.phantom = false;
  s.scene.files = {"/data/caf\xe9.nrrd"};
  s.scene.intensity = "/data/t1 \xc3\xa9t\xc3\xa9.nii.gz";
  s.scene.colours = "/data/\x01table.txt";
  const std::string path =
      (std::filesystem::temp_directory_path() / "bsr_latin1_session.json").string();
  save_session(s, path);
  const Session back = load_session(path);
  const std::string text = io::read_text_file(path, "session");
  std::filesystem::remove(path);
  ASSERT_EQ(back.scene.files.size(), 1u);
  EXPECT_EQ(back.scene.files[0], s.scene.files[0]);
  EXPECT_EQ(back.scene.intensity, s.scene.intensity);
  EXPECT_EQ(back.scene.colours, s.scene.colours);
  EXPECT_NE(text.find("\"bytes\": \"2f646174612f636166e92e6e727264\""), std::string::npos) << text;
  EXPECT_NE(text.find("\"intensity\": \"/data/t1 \xc3\xa9t\xc3\xa9.nii.gz\""), std::string::npos)
      << text;
}

// The slices' window/level opens as the intensities' full range, is refused when it is not a
// window, says once that it changed, and counts as an edit.
TEST(SceneModel, TheWindowLevelStartsAsTheFullRangeAndIsChecked) {
  SceneModel model = small_head();
  const auto [lo, hi] =
      std::minmax_element(model.volume().intensity.begin(), model.volume().intensity.end());
  const WindowLevel full = model.window_level();
  EXPECT_TRUE(full == model.full_range());
  EXPECT_NEAR(full.window, *hi - *lo, 1e-6 * (*hi - *lo));
  EXPECT_NEAR(full.level, 0.5 * (*hi + *lo), 1e-6 * (*hi - *lo));
  Recorder r;
  model.subscribe(r.listener());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const WindowLevel bad :
       {WindowLevel{0.0, 0.5}, WindowLevel{-1.0, 0.5}, WindowLevel{nan, 0.5}, WindowLevel{1.0, nan},
        WindowLevel{std::numeric_limits<double>::infinity(), 0.5}}) {
    EXPECT_THROW(model.set_window_level(bad), Error);
  }
  EXPECT_TRUE(model.window_level() == full);
  EXPECT_TRUE(r.changes.empty());
  EXPECT_FALSE(model.modified());
  model.set_window_level({100.0, 50.0});
  model.set_window_level({100.0, 50.0});  // the one held: nothing said
  ASSERT_EQ(r.changes.size(), 1u);
  EXPECT_EQ(r.changes[0].what, static_cast<unsigned>(kWindowLevelChanged));
  EXPECT_TRUE(model.modified());
  // A session saved before the slices had a window/level keeps the window's.
  CameraState cam;
  cam.position = {10, -300, 20};
  cam.focal_point = {1, 2, 3};
  cam.parallel_scale = 55;
  model.set_camera(cam);
  Session old = model.to_session();
  old.window_level.reset();
  model.apply_session(old);
  EXPECT_TRUE(model.window_level() == (WindowLevel{100.0, 50.0}));
  old.window_level = WindowLevel{-2.0, 0.0};
  EXPECT_THROW(model.apply_session(old), Error);
}

TEST(SceneModel, ARefusedSessionChangesNothing) {
  SceneModel model = small_head();
  Session s = model.to_session();
  s.source = "saved.json";
  s.substances[0].opacity = 0.1f;
  s.camera_position = {0, -100, 0};
  s.camera_view_up = {0, 0, 1};
  s.view_options->raycast_method = "splat";  // a mapper VTK does not have
  Recorder r;
  model.subscribe(r.listener());
  try {
    model.apply_session(s);
    ADD_FAILURE() << "a session with an unknown mapper was applied";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("saved.json: method 'splat'"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(r.changes.empty());
  EXPECT_NE(model.substances()[0].opacity, 0.1f);
  EXPECT_FALSE(model.camera().has_value());

  // Another scene's substances: refused by count, then by label.
  Session fewer = model.to_session();
  fewer.substances.pop_back();
  EXPECT_THROW(model.apply_session(fewer), Error);
  Session relabelled = model.to_session();
  relabelled.substances[1].label = 999;
  EXPECT_THROW(model.apply_session(relabelled), Error);
  EXPECT_TRUE(r.changes.empty());
}

TEST(SceneModel, APresetIsOneNoticeAndMarksTheSceneModified) {
  SceneModel model = small_head();
  Recorder r;
  model.subscribe(r.listener());
  Preset preset = preset_from("test", model.substances());
  for (auto& rule : preset.rules) rule.opacity = 0.5f;
  const std::size_t matched = model.apply_preset(preset);
  EXPECT_EQ(matched, model.substances().size());
  ASSERT_EQ(r.changes.size(), 1u);
  EXPECT_TRUE(model.modified());
  for (const Substance& s : model.substances()) EXPECT_EQ(s.opacity, 0.5f);
  model.mark_saved();
  EXPECT_FALSE(model.modified());
}

TEST(SceneModel, AListenerMayUnsubscribeWhileCalled) {
  SceneModel model = small_head();
  int calls = 0, id = 0;
  id = model.subscribe([&](const Change&) {
    ++calls;
    model.unsubscribe(id);
  });
  model.set_clip_enabled(false);
  model.set_clip_enabled(true);
  EXPECT_EQ(calls, 1);
}

// A standard view looks at the centre along its axis, with an up orthogonal to the view, and
// keeps the zoom of the camera before it.
TEST(SceneModel, AStandardViewLooksAlongItsAxisAndKeepsTheZoom) {
  SceneModel model = small_head();
  const glm::dvec3 c = model.volume().center_world();
  EXPECT_EQ(model.standard_camera(StandardView::Anterior).parallel_scale,
            model.volume().bounding_radius_mm());  // no camera yet: the volume fitted
  CameraState zoomed = model.standard_camera(StandardView::Left);
  zoomed.parallel_scale = 17.0;
  model.set_camera(zoomed);
  const glm::dvec3 sides[kStandardViewCount] = {{0, -1, 0}, {0, 1, 0}, {1, 0, 0},
                                                {-1, 0, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int v = 0; v < kStandardViewCount; ++v) {
    const CameraState cam = model.standard_camera(static_cast<StandardView>(v));
    SCOPED_TRACE(to_string(static_cast<StandardView>(v)));
    EXPECT_EQ(cam.focal_point, c);
    const glm::dvec3 d = glm::normalize(cam.position - cam.focal_point);
    EXPECT_NEAR(glm::length(d - sides[v]), 0.0, 1e-12);
    EXPECT_NEAR(glm::dot(d, cam.view_up), 0.0, 1e-12);
    EXPECT_EQ(cam.parallel_scale, 17.0);
  }
  EXPECT_STREQ(to_string(StandardView::Superior), "S");
}

}  // namespace
}  // namespace bsr::app

namespace bsr::app {
namespace {

TEST(SceneModel, TheCrosshairStaysInTheVolumeAndIsNotAnEdit) {
  SceneModel model = small_head();
  std::vector<Change> changes;
  model.subscribe([&](const Change& c) { changes.push_back(c); });
  EXPECT_EQ(model.crosshair(), model.volume().center_world());
  const WorldBox b = world_box(model.volume());
  model.set_crosshair(b.lo + glm::dvec3(5.0));
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0].what, static_cast<unsigned>(kCrosshairChanged));
  EXPECT_FALSE(model.modified());  // looking around, as the camera
  model.set_crosshair(b.lo + glm::dvec3(5.0));
  EXPECT_EQ(changes.size(), 1u);                             // the one held
  model.set_crosshair(b.hi + glm::dvec3(100.0, -0.0, 1e9));  // outside: onto the box
  EXPECT_EQ(model.crosshair(), glm::dvec3(b.hi.x, b.hi.y, b.hi.z));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(model.set_crosshair({nan, 0.0, 0.0}), Error);
  EXPECT_THROW(model.set_crosshair({0.0, std::numeric_limits<double>::infinity(), 0.0}), Error);
  EXPECT_EQ(model.crosshair(), glm::dvec3(b.hi.x, b.hi.y, b.hi.z));
}

TEST(SceneModel, FourUpShowsBsrAloneOfTheMethodsAndSessionsKeepIt) {
  SceneModel model = small_head();
  std::vector<Change> changes;
  model.subscribe([&](const Change& c) { changes.push_back(c); });
  EXPECT_EQ(model.layout(), Layout::Comparison);
  for (ViewId v : {ViewId::Bsr, ViewId::Raycast, ViewId::Surface}) EXPECT_TRUE(model.view_shown(v));
  model.set_layout(Layout::FourUp);
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0].what, static_cast<unsigned>(kLayoutChanged));
  EXPECT_TRUE(model.modified());
  EXPECT_TRUE(model.view_shown(ViewId::Bsr));
  EXPECT_FALSE(model.view_shown(ViewId::Raycast));
  EXPECT_FALSE(model.view_shown(ViewId::Surface));
  EXPECT_TRUE(model.view_visible(ViewId::Raycast));  // still on for the comparison
  // Out and back: the layout and the crosshair with the rest.
  CameraState cam;
  cam.position = {10, -300, 20};
  cam.focal_point = {1, 2, 3};
  cam.parallel_scale = 55;
  model.set_camera(cam);
  const glm::dvec3 point = model.volume().center_world() + glm::dvec3(4.0, -8.0, 12.0);
  model.set_crosshair(point);
  model.set_slice_fill(0.4f);
  EXPECT_THROW(model.set_slice_fill(-0.1f), Error);
  EXPECT_THROW(model.set_slice_fill(std::numeric_limits<float>::quiet_NaN()), Error);
  Session s = model.to_session();
  ASSERT_TRUE(s.layout && s.crosshair);
  s.scene.dicom_series = "1.2.840.9";  // kept beside the files it picks from
  EXPECT_EQ(*s.layout, Layout::FourUp);
  const std::string path =
      (std::filesystem::temp_directory_path() / "bsr_layout_session.json").string();
  save_session(s, path);
  const Session back = load_session(path);
  std::filesystem::remove(path);
  EXPECT_EQ(back.scene.dicom_series, "1.2.840.9");
  SceneModel other = small_head();
  other.apply_session(back);
  EXPECT_EQ(other.layout(), Layout::FourUp);
  EXPECT_EQ(other.crosshair(), point);
  EXPECT_EQ(other.slice_fill(), 0.4f);
  // Saved before the layouts: the window's stays. A session refused for anything (here a
  // window of zero; a name that is no layout is refused by the reader, HostileDocuments) is
  // refused whole: its layout is not applied either.
  Session old = s;
  old.layout.reset();
  old.crosshair.reset();
  other.set_layout(Layout::Comparison);
  other.apply_session(old);
  EXPECT_EQ(other.layout(), Layout::Comparison);
  Session bad = s;
  bad.window_level = WindowLevel{0.0, 0.5};
  bad.plane_origin += glm::dvec3(1.0);
  EXPECT_THROW(other.apply_session(bad), Error);
  EXPECT_EQ(other.layout(), Layout::Comparison);
  EXPECT_FALSE(other.plane().origin == bad.plane_origin);
}

// Rulers and fiducials: checked before they are kept, fiducials named F-1, F-2, ... where no
// name is given, each add and removal one notice and an edit, and a session carries them out
// and back (a bad one in a session refuses the whole session).
TEST(SceneModel, RulersAndFiducialsAreCheckedNamedAndKept) {
  SceneModel model = small_head();
  Recorder r;
  model.subscribe(r.listener());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(model.add_ruler({{0, 0, 0}, {0, 0, 0}}), Error);  // no length
  EXPECT_THROW(model.add_ruler({{0, 0, 0}, {nan, 0, 0}}), Error);
  EXPECT_THROW(model.add_fiducial({0, nan, 0}), Error);
  EXPECT_THROW(model.add_fiducial({0, 0, 0}, std::string(65, 'x')), Error);
  EXPECT_TRUE(r.changes.empty());
  EXPECT_FALSE(model.modified());
  model.add_ruler({{0, 0, 0}, {3, 4, 0}});
  EXPECT_EQ(model.rulers()[0].length_mm(), 5.0);
  EXPECT_EQ(model.add_fiducial({1, 2, 3}), "F-1");
  EXPECT_EQ(model.add_fiducial({4, 5, 6}, "entry point"), "entry point");
  EXPECT_EQ(model.add_fiducial({7, 8, 9}), "F-2");
  model.remove_fiducial(0);
  EXPECT_EQ(model.add_fiducial({1, 1, 1}), "F-1");  // the free number again
  ASSERT_EQ(r.changes.size(), 6u);                  // (the rename below is the seventh)
  for (const Change& c : r.changes) EXPECT_EQ(c.what, static_cast<unsigned>(kMeasurementsChanged));
  EXPECT_TRUE(model.modified());
  model.rename_fiducial(1, "target");
  EXPECT_EQ(model.fiducials()[1].name, "target");
  EXPECT_THROW(model.rename_fiducial(1, ""), Error);
  EXPECT_THROW(model.rename_fiducial(9, "x"), Error);
  EXPECT_EQ(model.fiducials()[1].name, "target");
  EXPECT_THROW(model.remove_ruler(1), Error);
  EXPECT_THROW(model.remove_fiducial(3), Error);
  // Out and back through a file.
  CameraState cam;
  cam.position = {10, -300, 20};
  cam.focal_point = {1, 2, 3};
  cam.parallel_scale = 55;
  model.set_camera(cam);
  const std::string path =
      (std::filesystem::temp_directory_path() / "bsr_measurements_session.json").string();
  save_session(model.to_session(), path);
  Session back = load_session(path);
  std::filesystem::remove(path);
  SceneModel other = small_head();
  other.apply_session(back);
  EXPECT_EQ(other.rulers(), model.rulers());
  EXPECT_EQ(other.fiducials(), model.fiducials());
  back.fiducials.emplace_back("", glm::dvec3(0.0));  // no name: refused, nothing applied
  back.plane_origin += glm::dvec3(1.0);
  other.clear_measurements();
  EXPECT_THROW(other.apply_session(back), Error);
  EXPECT_TRUE(other.rulers().empty());
  EXPECT_FALSE(other.plane().origin == back.plane_origin);
  // The pointer's mode is not kept and is not an edit.
  SceneModel fresh = small_head();
  fresh.set_pointer_mode(PointerMode::Ruler);
  EXPECT_EQ(fresh.pointer_mode(), PointerMode::Ruler);
  EXPECT_FALSE(fresh.modified());
}

}  // namespace
}  // namespace bsr::app
