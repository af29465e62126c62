// MainWindow: the toolbar and the menus, and what their actions call.
#include "main_window.hpp"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QComboBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QSignalBlocker>
#include <QSlider>
#include <QSpinBox>
#include <QStandardItemModel>
#include <QStatusBar>
#include <QToolBar>
#include <QUndoStack>
#include <QtConcurrent/QtConcurrent>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "bsr_io/dicom_reader.hpp"

namespace bsr::gui {

void MainWindow::run_guarded(const std::function<void()>& action) {
  try {
    action();
  } catch (const std::exception& e) {
    QMessageBox::warning(this, "bsr-viewer", e.what());
  }
}

void MainWindow::save_with_dialog(const QString& title, const QString& name, const QString& filter,
                                  const std::function<void(const std::string&)>& save) {
  const QString f = QFileDialog::getSaveFileName(this, title, name, filter);
  if (f.isEmpty()) return;
  run_guarded([&] {
    save(f.toStdString());
    show_message("saved " + f);
  });
}

void MainWindow::build_toolbar() {
  // The standard views, as 3D Slicer's 3D view offers them, and the resets.
  QToolBar* views = addToolBar("Standard views");
  views->setObjectName("standard_views");
  const char* const sides[app::kStandardViewCount] = {"anterior", "posterior", "left",
                                                      "right",    "superior",  "inferior"};
  for (int v = 0; v < app::kStandardViewCount; ++v) {
    const auto view = static_cast<app::StandardView>(v);
    QAction* a = views->addAction(app::to_string(view));
    a->setObjectName(QString("view_") + app::to_string(view));
    a->setToolTip(
        QString("Look at the head from the patient's %1 side (the zoom kept)").arg(sides[v]));
    connect(a, &QAction::triggered, this, [this, view] { show_standard_view(view); });
  }
  QAction* fit = views->addAction("Fit");
  fit->setToolTip("Fit the camera to the volume, not to the props (the r key)");
  connect(fit, &QAction::triggered, this, [this] { fit_camera(); });
  QAction* reset = views->addAction("Reset plane");
  reset->setObjectName("reset_plane");
  reset->setToolTip("The plane back to coronal through the volume's centre");
  connect(reset, &QAction::triggered, this, [this] { reset_plane(); });

  // What a left click does in the slices and on surfaces in the 3D view.
  QToolBar* pointer = addToolBar("Pointer");
  pointer->setObjectName("pointer_toolbar");
  auto* pointer_group = new QActionGroup(this);
  const struct {
    const char* name;
    const char* object;
    const char* tip;
    app::PointerMode mode;
  } kModes[] = {{"Crosshair", "pointer_crosshair",
                 "A click or drag in a slice, or a click on a surface in 3D, moves the crosshair",
                 app::PointerMode::Crosshair},
                {"Ruler", "pointer_ruler",
                 "Measure in mm: drag in a slice, or click two points on surfaces in the 3D view "
                 "(the rulers are listed in Measurements and kept in sessions)",
                 app::PointerMode::Ruler},
                {"Fiducial", "pointer_fiducial",
                 "Place a named point: click in a slice or on a surface in the 3D view",
                 app::PointerMode::Fiducial}};
  for (std::size_t k = 0; k < std::size(kModes); ++k) {
    QAction* a = pointer_actions_[k] = pointer->addAction(kModes[k].name);
    a->setObjectName(kModes[k].object);
    a->setToolTip(kModes[k].tip);
    a->setCheckable(true);
    a->setChecked(model_->pointer_mode() == kModes[k].mode);
    pointer_group->addAction(a);
    const app::PointerMode m = kModes[k].mode;
    connect(a, &QAction::triggered, this, [this, m] { model_->set_pointer_mode(m); });
  }

  // The slices: how opaque the labels lie over the intensities (outlines only at 0).
  QToolBar* slices = addToolBar("Slices");
  slices->setObjectName("slices_toolbar");
  slices->addWidget(new QLabel(" label fill: "));
  auto* fill = slice_fill_ = new QSlider(Qt::Horizontal);
  fill->setObjectName("slice_fill");
  fill->setRange(0, 100);
  fill->setMaximumWidth(120);
  fill->setValue(static_cast<int>(std::lround(100.0f * model_->slice_fill())));
  fill->setToolTip(
      "How opaque each substance's colour lies over the slices' intensities, inside its "
      "outline: 0 (left) outlines only, 100 the colours alone");
  connect(fill, &QSlider::valueChanged, this, [this](int v) {
    run_guarded([&] { model_->set_slice_fill(static_cast<float>(v) / 100.0f); });
  });
  slices->addWidget(fill);

  QToolBar* bar = addToolBar("VTK views");
  bar->addWidget(new QLabel(" ray cast: "));
  auto* mapper = mapper_box_ = new QComboBox;
  mapper->addItems({"CPU (fixed point)", "GPU"});
  mapper->setToolTip(
      "The ray cast view's mapper: vtkFixedPointVolumeRayCastMapper (CPU) or "
      "vtkGPUVolumeRayCastMapper");
  bar->addWidget(mapper);
  auto* blend = blend_box_ = new QComboBox;
  blend->addItems({"labels", "composite", "mip", "average"});
  blend->setToolTip(
      "What the ray cast shows: the label map in the substances' colours, or the "
      "intensities composited, as a maximum or as an average");
  if (!model_->volume().has_intensity()) {
    for (int i = 1; i < 4; ++i) {
      qobject_cast<QStandardItemModel*>(blend->model())->item(i)->setEnabled(false);
    }
  }
  bar->addWidget(blend);
  bar->addWidget(new QLabel(" step (voxels) "));
  auto* step = step_box_ = new QDoubleSpinBox;
  step->setRange(0.1, 4.0);
  step->setSingleStep(0.25);
  step->setToolTip("The ray cast's sample distance, in units of the smallest voxel spacing");
  bar->addWidget(step);
  auto* interpolation = interpolation_box_ = new QComboBox;
  interpolation->addItems({"nearest", "linear"});
  interpolation->setToolTip("How the ray cast samples between voxels");
  bar->addWidget(interpolation);
  bar->addSeparator();
  bar->addWidget(new QLabel(" surfaces: "));
  auto* algorithm = algorithm_box_ = new QComboBox;
  algorithm->addItems({"discrete flying edges", "discrete marching cubes"});
  algorithm->setToolTip("How the surfaces view extracts each substance's surface");
  bar->addWidget(algorithm);
  bar->addWidget(new QLabel(" smoothing "));
  auto* smoothing = smoothing_box_ = new QSpinBox;
  smoothing->setRange(0, 200);
  smoothing->setSingleStep(10);
  smoothing->setToolTip("Windowed-sinc smoothing iterations of the surfaces (0: none)");
  bar->addWidget(smoothing);
  show_view_options();

  auto raycast_changed = [this, mapper, blend, step, interpolation] {
    vtk::VtkViewOptions o = model_->view_options(app::ViewId::Raycast);
    o.method =
        mapper->currentIndex() == 1 ? vtk::VtkMethod::RaycastGpu : vtk::VtkMethod::RaycastCpu;
    o.blend = vtk::parse_blend(blend->currentText().toStdString());
    o.sample_distance_voxels = step->value();
    o.linear_interpolation = interpolation->currentIndex() == 1;
    run_guarded([&] { set_vtk_options(kRaycast, o); });
  };
  connect(mapper, QOverload<int>::of(&QComboBox::currentIndexChanged), this, raycast_changed);
  connect(blend, QOverload<int>::of(&QComboBox::currentIndexChanged), this, raycast_changed);
  connect(step, &QDoubleSpinBox::editingFinished, this, raycast_changed);
  connect(interpolation, QOverload<int>::of(&QComboBox::currentIndexChanged), this,
          raycast_changed);
  auto surface_changed = [this, algorithm, smoothing] {
    vtk::VtkViewOptions o = model_->view_options(app::ViewId::Surface);
    o.marching_cubes = algorithm->currentIndex() == 1;
    o.smoothing_iterations = smoothing->value();
    run_guarded([&] { set_vtk_options(kSurface, o); });
  };
  connect(algorithm, QOverload<int>::of(&QComboBox::currentIndexChanged), this, surface_changed);
  connect(smoothing, &QSpinBox::editingFinished, this, surface_changed);
}

void MainWindow::show_view_options() {
  if (!mapper_box_) return;
  const vtk::VtkViewOptions& r = model_->view_options(app::ViewId::Raycast);
  const vtk::VtkViewOptions& f = model_->view_options(app::ViewId::Surface);
  const QSignalBlocker b1(mapper_box_), b2(blend_box_), b3(step_box_), b4(interpolation_box_),
      b5(algorithm_box_), b6(smoothing_box_);
  mapper_box_->setCurrentIndex(r.method == vtk::VtkMethod::RaycastGpu ? 1 : 0);
  blend_box_->setCurrentText(vtk::to_string(r.blend));
  step_box_->setValue(r.sample_distance_voxels);
  interpolation_box_->setCurrentIndex(r.linear_interpolation ? 1 : 0);
  algorithm_box_->setCurrentIndex(f.marching_cubes ? 1 : 0);
  smoothing_box_->setValue(f.smoothing_iterations);
}

void MainWindow::request_open_pair(const QString& labels, const QString& intensity) {
  app::SceneOptions o;
  o.files = {labels.toStdString()};
  o.intensity = intensity.toStdString();
  emit openRequested(o);
}

void MainWindow::request_open_dicom(const QString& folder, const QString& labels) {
  run_guarded([&] {
    std::vector<io::DicomSeries> series;
    {
      QApplication::setOverrideCursor(Qt::WaitCursor);  // its headers are read
      struct Restore {
        ~Restore() { QApplication::restoreOverrideCursor(); }
      } restore;
      series = io::list_dicom_series(folder.toStdString());
    }
    std::size_t chosen = 0;
    if (series.size() > 1) {
      QStringList items;
      for (const io::DicomSeries& s : series) {
        items << QString("%1 (%2, %3 files, %4x%5)  %6")
                     .arg(QString::fromStdString(s.description.empty() ? "no description"
                                                                       : s.description),
                          QString::fromStdString(s.modality.empty() ? "?" : s.modality))
                     .arg(s.files)
                     .arg(s.columns)
                     .arg(s.rows)
                     .arg(QString::fromStdString(s.uid));
      }
      const int pick = series_chooser_ ? series_chooser_(items) : [&] {
        bool ok = false;
        const QString item = QInputDialog::getItem(
            this, "DICOM series", "The folder holds several series; open:", items, 0, false, &ok);
        return ok ? static_cast<int>(items.indexOf(item)) : -1;
      }();
      if (pick < 0 || pick >= static_cast<int>(series.size())) return;  // cancelled
      chosen = static_cast<std::size_t>(pick);
    }
    app::SceneOptions o;
    if (!labels.isEmpty()) o.files = {labels.toStdString()};
    o.intensity = folder.toStdString();
    o.dicom_series = series[chosen].uid;
    emit openRequested(o);
  });
}

void MainWindow::set_recent(const std::vector<app::RecentEntry>& entries) {
  recent_menu_->clear();
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const app::RecentEntry& e = entries[i];
    // One arg() for both, so a "%1" in a file name is not substituted; "&" shown as itself.
    QAction* a = recent_menu_->addAction(
        QString("&%1 %2").arg(i + 1 < 10 ? QString::number(i + 1) : QString("0"),
                              QString::fromStdString(e.label()).replace("&", "&&")));
    a->setObjectName(QString("recent_%1").arg(i));
    a->setToolTip(QString::fromStdString(
        e.session.empty() ? e.labels + (e.intensity.empty() ? "" : "\n" + e.intensity)
                          : e.session));
    connect(a, &QAction::triggered, this, [this, e] {
      if (!e.session.empty()) {
        emit sessionOpenRequested(QString::fromStdString(e.session));
      } else {
        emit openRequested(e.scene());
      }
    });
  }
  if (entries.empty()) {
    recent_menu_->addAction("(nothing opened yet)")->setEnabled(false);
  } else {
    recent_menu_->addSeparator();
    QAction* clear = recent_menu_->addAction("Clear list");
    clear->setObjectName("recent_clear");
    connect(clear, &QAction::triggered, this, [this] { emit recentClearRequested(); });
  }
}

void MainWindow::build_menus() {
  QMenu* file = menuBar()->addMenu("&File");
  QAction* open = file->addAction("&Open label map...");
  open->setShortcut(QKeySequence::Open);
  connect(open, &QAction::triggered, this, [this] {
    const QString f = QFileDialog::getOpenFileName(
        this, "Open a label map", QString(),
        "Volumes (*.nrrd *.nhdr *.seg.nrrd *.vtk *.vti *.mha *.mhd *.nii *.nii.gz);;All files (*)");
    if (f.isEmpty()) return;
    app::SceneOptions o;
    o.files = {f.toStdString()};
    emit openRequested(o);
  });
  QAction* open_pair = file->addAction("Open label map &with intensity image...");
  open_pair->setObjectName("open_pair");
  open_pair->setToolTip(
      "A label map, then the intensity image on its grid: the substances from the labels, "
      "their normals and the cut's grey values from the intensities");
  connect(open_pair, &QAction::triggered, this, [this] {
    const QString volumes =
        "Volumes (*.nrrd *.nhdr *.seg.nrrd *.vtk *.vti *.mha *.mhd *.nii *.nii.gz);;All files (*)";
    const QString labels =
        QFileDialog::getOpenFileName(this, "Open a label map", QString(), volumes);
    if (labels.isEmpty()) return;
    const QString intensity = QFileDialog::getOpenFileName(
        this, "Open its intensity image", QFileInfo(labels).absolutePath(), volumes);
    if (intensity.isEmpty()) return;
    request_open_pair(labels, intensity);
  });
  QAction* open_intensity = file->addAction("Open &intensity image (substances by threshold)...");
  connect(open_intensity, &QAction::triggered, this, [this] {
    const QString f = QFileDialog::getOpenFileName(
        this, "Open an intensity image", QString(),
        "Volumes (*.nrrd *.nhdr *.vtk *.vti *.mha *.mhd *.nii *.nii.gz);;All files (*)");
    if (f.isEmpty()) return;
    app::SceneOptions o;
    o.intensity = f.toStdString();
    emit openRequested(o);
  });
  QAction* open_dicom = file->addAction("Open &DICOM series...");
  open_dicom->setObjectName("open_dicom");
  open_dicom->setToolTip(
      "A folder of DICOM files as the intensity image (the series chosen where it holds "
      "several), then its label map, or Cancel for substances by threshold");
  connect(open_dicom, &QAction::triggered, this, [this] {
    const QString folder = QFileDialog::getExistingDirectory(this, "Open a folder of DICOM files");
    if (folder.isEmpty()) return;
    const QString labels = QFileDialog::getOpenFileName(
        this, "Its label map (Cancel: substances by threshold)", folder,
        "Volumes (*.nrrd *.nhdr *.seg.nrrd *.vtk *.vti *.mha *.mhd *.nii *.nii.gz);;All files (*)");
    request_open_dicom(folder, labels);
  });
  recent_menu_ = file->addMenu("Open &recent");
  recent_menu_->setObjectName("recent");
  set_recent({});
  file->addSeparator();
  QAction* load = file->addAction("Open &session...");
  connect(load, &QAction::triggered, this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, "Open a session", QString(),
                                                   "Sessions (*.json);;All files (*)");
    if (!f.isEmpty()) emit sessionOpenRequested(f);
  });
  QAction* save = file->addAction("&Save session...");
  save->setShortcut(QKeySequence::Save);
  connect(save, &QAction::triggered, this, [this] {
    save_with_dialog("Save the session", "session.json", "Sessions (*.json)",
                     [this](const std::string& path) { save_session_to(path); });
  });
  for (int i = 0; i < kViewCount; ++i) {
    QAction* one =
        file->addAction(QString("Screenshot of the %1 view...").arg(app::ViewSet::kViewNames[i]));
    connect(one, &QAction::triggered, this, [this, i] {
      save_with_dialog("Save a screenshot", "view.png", "PNG images (*.png)",
                       [this, i](const std::string& path) { save_screenshot(path, i); });
    });
  }
  QAction* shot = file->addAction("Screens&hot of the views...");
  connect(shot, &QAction::triggered, this, [this] {
    save_with_dialog("Save a screenshot", "views.png", "PNG images (*.png)",
                     [this](const std::string& path) { save_screenshot(path); });
  });
  file->addSeparator();
  QAction* quit = file->addAction("&Quit");
  quit->setShortcut(QKeySequence::Quit);
  connect(quit, &QAction::triggered, this, [this] { close(); });
  QMenu* edit = menuBar()->addMenu("&Edit");
  QAction* undo = undo_->createUndoAction(this, "&Undo");
  undo->setObjectName("undo");
  undo->setShortcut(QKeySequence::Undo);
  QAction* redo = undo_->createRedoAction(this, "&Redo");
  redo->setObjectName("redo");
  redo->setShortcut(QKeySequence::Redo);
  edit->addAction(undo);
  edit->addAction(redo);

  QMenu* presets = menuBar()->addMenu("&Presets");
  const QDir dir(QString(BSR_RESOURCE_DIR) + "/presets");
  for (const QString& name : dir.entryList({"*.json"}, QDir::Files, QDir::Name)) {
    const std::string path = dir.filePath(name).toStdString();
    QString title = name;
    try {
      title = QString::fromStdString(app::load_preset(path).name);
    } catch (const std::exception&) {
      // listed by its file name; loading it says what is wrong
    }
    QAction* a = presets->addAction(title);
    connect(a, &QAction::triggered, this, [this, path] {
      run_guarded([&] {
        const std::size_t n = apply_preset(app::load_preset(path));
        show_message(QString("preset matched %1 substances").arg(n));
      });
    });
  }
  presets->addSeparator();
  QAction* load_preset = presets->addAction("Load preset...");
  connect(load_preset, &QAction::triggered, this, [this] {
    const QString f = QFileDialog::getOpenFileName(
        this, "Load a preset", QString(BSR_RESOURCE_DIR) + "/presets", "Presets (*.json)");
    if (f.isEmpty()) return;
    run_guarded([&] {
      const std::size_t n = apply_preset(app::load_preset(f.toStdString()));
      show_message(QString("preset matched %1 substances").arg(n));
    });
  });
  QAction* save_preset = presets->addAction("Save substances as preset...");
  connect(save_preset, &QAction::triggered, this, [this] {
    save_with_dialog(
        "Save a preset", "preset.json", "Presets (*.json)", [this](const std::string& path) {
          app::save_preset(
              app::preset_from(QFileInfo(QString::fromStdString(path)).baseName().toStdString(),
                               model_->substances()),
              path);
        });
  });
  QMenu* view = menuBar()->addMenu("&View");
  // The layouts, one checked: the methods compared, or the slices read (as 3D Slicer's).
  QMenu* layouts = view->addMenu("Layout");
  auto* layout_group = new QActionGroup(this);
  const struct {
    const char* name;
    const char* object;
    const char* keys;
    const char* tip;
    app::Layout layout;
  } kLayouts[] = {
      {"Comparison", "layout_comparison", "Ctrl+1",
       "BSR, the VTK ray cast and the VTK surfaces side by side, on one camera and one cut",
       app::Layout::Comparison},
      {"Four-up", "layout_four_up", "Ctrl+2",
       "The axial, sagittal and coronal slices through the crosshair, and BSR's 3D view: a "
       "click in a slice or on a surface in 3D moves the crosshair, the wheel steps a slice",
       app::Layout::FourUp}};
  for (std::size_t k = 0; k < std::size(kLayouts); ++k) {
    QAction* a = layout_actions_[k] = layouts->addAction(kLayouts[k].name);
    a->setObjectName(kLayouts[k].object);
    a->setShortcut(QKeySequence(kLayouts[k].keys));
    a->setToolTip(kLayouts[k].tip);
    a->setStatusTip(kLayouts[k].tip);
    a->setCheckable(true);
    a->setData(static_cast<int>(kLayouts[k].layout));
    a->setChecked(model_->layout() == kLayouts[k].layout);
    layout_group->addAction(a);
    const app::Layout l = kLayouts[k].layout;
    connect(a, &QAction::triggered, this, [this, l] { set_layout(l); });
  }
  for (int i = 0; i < kViewCount; ++i) {
    QAction* a = view_actions_[i] = view->addAction(app::ViewSet::kViewNames[i]);
    a->setCheckable(true);
    a->setChecked(view_visible(i));
    connect(a, &QAction::toggled, this, [this, i](bool on) { set_view_visible(i, on); });
  }
  const char* const prop_names[app::kShownPropCount] = {"Stereotactic frame", "Wand"};
  for (int p = 0; p < app::kShownPropCount; ++p) {
    QAction* a = prop_actions_[p] = view->addAction(prop_names[p]);
    a->setCheckable(true);
    a->setChecked(model_->prop_visible(static_cast<app::ShownProp>(p)));
    connect(a, &QAction::toggled, this,
            [this, p](bool on) { set_prop_visible(static_cast<app::ShownProp>(p), on); });
  }
  view->addSeparator();
  QAction* clip = clip_action_ = view->addAction("Clip plane");
  clip->setCheckable(true);
  clip->setChecked(model_->clip_enabled());
  connect(clip, &QAction::toggled, this, [this](bool on) { set_clip_enabled(on); });
  // How far the plane cuts, one choice for every view (the ray casts' caption says where they
  // cannot follow the polygon).
  auto* extent_group = new QActionGroup(this);
  const std::pair<ClipExtent, const char*> kExtents[] = {
      {ClipExtent::WholePlane, "Cut the whole plane"},
      {ClipExtent::Polygon, "Cut inside the rectangle only"}};
  for (const auto& [extent, name] : kExtents) {
    QAction* a = view->addAction(name);
    a->setObjectName(QString("cut_") + to_string(extent));
    a->setCheckable(true);
    a->setData(static_cast<int>(extent));
    a->setChecked(model_->cut_extent() == extent);
    extent_group->addAction(a);
    cut_actions_.push_back(a);
    const ClipExtent e = extent;
    connect(a, &QAction::triggered, this, [this, e] { model_->set_cut_extent(e); });
  }
  QAction* lock = lock_action_ = view->addAction("Lock plane");
  lock->setCheckable(true);
  lock->setShortcut(QKeySequence("Ctrl+L"));
  lock->setToolTip(
      "The plane takes no drags: every drag turns the camera. Unlocked, drag the "
      "plane's corner handles or its arrows, or Shift-drag anywhere on it");
  connect(lock, &QAction::toggled, this, [this](bool on) { set_plane_locked(on); });
  QAction* fit = view->addAction("Fit the volume (r)");
  connect(fit, &QAction::triggered, this, [this] { fit_camera(); });
  // The slice's window/level: the full range, and the CT presets (right-drag on the slice
  // sets any other).
  QMenu* wl = view->addMenu("Slice &window/level");
  wl->setObjectName("window_level");
  wl->setEnabled(model_->volume().has_intensity());
  QAction* full = wl->addAction("Full range");
  full->setObjectName("wl_full");
  connect(full, &QAction::triggered, this,
          [this] { run_guarded([this] { model_->set_window_level(model_->full_range()); }); });
  for (const app::WindowLevelPreset& p : app::kCtWindowLevelPresets) {
    QAction* a = wl->addAction(QString("%1: W %2, L %3")
                                   .arg(p.name)
                                   .arg(p.value.window, 0, 'g', 6)
                                   .arg(p.value.level, 0, 'g', 6));
    a->setObjectName(QString("wl_") + QString(p.name).section(' ', 0, 0).toLower());
    const app::WindowLevel value = p.value;
    connect(a, &QAction::triggered, this,
            [this, value] { run_guarded([this, value] { model_->set_window_level(value); }); });
  }

  QMenu* tracking = menuBar()->addMenu("&Tracking");
  connect(tracking->addAction("Drive the props with a SpaceMouse"), &QAction::triggered, this,
          [this] { run_guarded([this] { start_spacemouse(); }); });
  connect(tracking->addAction("ArUco markers (camera or video)..."), &QAction::triggered, this,
          [this] {
            const QString f = QFileDialog::getOpenFileName(this, "ArUco configuration",
                                                           QString(BSR_RESOURCE_DIR) + "/tracking",
                                                           "ArUco configuration (*.json)");
            if (!f.isEmpty()) run_guarded([&] { start_aruco(f.toStdString()); });
          });
  connect(tracking->addAction("Replay a pose log..."), &QAction::triggered, this, [this] {
    const QString f = QFileDialog::getOpenFileName(
        this, "Pose log", QString(BSR_RESOURCE_DIR) + "/poses", "Pose logs (*.csv)");
    if (!f.isEmpty()) run_guarded([&] { start_replay(f.toStdString()); });
  });
  QAction* record = tracking->addAction("Record poses...");
  QAction* stop = tracking->addAction("Stop recording");
  connect(record, &QAction::triggered, this, [this] {
    const QString f =
        QFileDialog::getSaveFileName(this, "Record poses to", "poses.csv", "Pose logs (*.csv)");
    if (!f.isEmpty()) run_guarded([&] { start_recording(f.toStdString()); });
  });
  connect(stop, &QAction::triggered, this, [this] { run_guarded([this] { stop_recording(); }); });
}

}  // namespace bsr::gui
