// MainWindow: the layout (the views' panes, the readout and stage lines, the docks) and its
// wiring to the scene model and the view set. Its menus and toolbar, documents (sessions,
// presets, screenshots) and tracking are in main_window_menus.cpp, main_window_documents.cpp
// and main_window_tracking.cpp; the views themselves are app::ViewSet (render/view_set.hpp).
#include "main_window.hpp"

#include <QAction>
#include <QCoreApplication>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSlider>
#include <QStatusBar>
#include <QUndoStack>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

#include "bsr/error.hpp"
#include "qt_view_host.hpp"
#include "slice_panel.hpp"
#include "substance_table.hpp"
#include "tracking_panel.hpp"
#include "view_pane.hpp"

namespace bsr::gui {

namespace {

std::vector<std::size_t> voxel_counts(const Volume& v, const std::vector<Substance>& subs) {
  std::vector<std::size_t> histogram(65536, 0);
  for (std::uint16_t l : v.labels) ++histogram[l];
  std::vector<std::size_t> out;
  out.reserve(subs.size());
  for (const auto& s : subs) out.push_back(histogram[s.label]);
  return out;
}

}  // namespace

void prepare(SceneInput& input) {
  if (!input.bsr) {
    input.bsr = std::make_shared<bsr::Renderer>(input.volume, input.substances);
    // Stage 1 (surface voxels, normals, face masks) runs here rather than at the first frame.
    for (std::size_t i = 0; i < input.substances.size(); ++i) input.bsr->surface_voxel_count(i);
  }
}

MainWindow::MainWindow(SceneInput input, QWidget* parent) : QMainWindow(parent) {
  if (!input.volume) throw Error("viewer: no volume");
  prepare(input);
  model_ = std::make_unique<app::SceneModel>(input.volume, std::move(input.substances),
                                             std::move(input.source), std::move(input.title),
                                             input.raycast);
  tracking_ = std::make_unique<app::TrackingController>(*model_);
  setWindowTitle(QString("bsr-viewer - ") + QString::fromStdString(model_->title()));
  undo_ = new QUndoStack(this);
  build_views(input.bsr, {nullptr, std::move(input.raycast_view), std::move(input.surface_view)});
  build_docks();
  build_menus();
  build_toolbar();
  model_listener_ = model_->subscribe([this](const app::Change& c) { on_model_changed(c); });
  update_status();
  if (!input.warnings.empty()) {
    QStringList lines;
    for (const std::string& w : input.warnings) lines << QString::fromStdString(w);
    show_message("warning: " + lines.join("; "), 20000);
  }
  setAcceptDrops(true);
  resize(1500, 900);
}

void MainWindow::build_views(std::shared_ptr<bsr::Renderer> bsr, app::ViewSet::VtkViews given) {
  // One area holds every view, the three methods' panes and the three orthogonal slices; the
  // layout (arrange_views) only places and shows them, so no render window is ever reparented.
  views_area_ = new QWidget;
  views_grid_ = new QGridLayout(views_area_);
  views_grid_->setContentsMargins(0, 0, 0, 0);
  views_grid_->setSpacing(3);
  app::ViewSet::Windows windows;
  for (int i = 0; i < kViewCount; ++i) {
    panes_[i] = new ViewPane(app::ViewSet::kViewNames[i], views_area_);
    windows[static_cast<std::size_t>(i)] = panes_[i]->window();
  }
  for (int a = 0; a < app::kSliceAxisCount; ++a) {
    slices_[a] = new SlicePanel(*model_, static_cast<app::SliceAxis>(a), views_area_);
    slices_[a]->hide();
    connect(slices_[a], &SlicePanel::failed, this,
            [this](const QString& why) { show_message(why); });
    connect(slices_[a], &SlicePanel::pointed, this, &MainWindow::show_readout);
  }
  arrange_views();
  host_ = new QtViewHost(
      this,
      [this](const std::string& text, int ms) { show_message(QString::fromStdString(text), ms); },
      [this] { update_status(); }, [this] { return isVisible(); });
  // The VTK views are built on workers (a surface extraction or a volume mapper's set-up
  // takes seconds on a real head) and each appears when it is ready; BSR's picture does not
  // wait for them.
  view_set_ = std::make_unique<app::ViewSet>(*model_, std::move(bsr), windows, *host_,
                                             std::move(given), BSR_RESOURCE_DIR);

  auto* central = new QWidget;
  auto* v = new QVBoxLayout(central);
  v->addWidget(views_area_, 1);
  // What is under the pointer, in a line of its own that is always there (the status bar's
  // messages come and go, and are for what the window did).
  readout_label_ = new QLabel;
  readout_label_->setObjectName("readout");
  readout_label_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  readout_label_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  v->addWidget(readout_label_);
  stages_label_ = new QLabel;
  stages_label_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  v->addWidget(stages_label_);
  setCentralWidget(central);
}

void MainWindow::build_docks() {
  slice_panel_ = new SlicePanel(*model_);
  connect(slice_panel_, &SlicePanel::pointed, this, &MainWindow::show_readout);
  connect(slice_panel_, &SlicePanel::failed, this,
          [this](const QString& why) { show_message(why); });
  auto* slice_dock = new QDockWidget("Slice on the plane");
  slice_dock->setWidget(slice_panel_);
  addDockWidget(Qt::RightDockWidgetArea, slice_dock);

  table_ = new SubstanceTable(*model_, voxel_counts(model_->volume(), model_->substances()));
  auto* substances = new QWidget;
  auto* column = new QVBoxLayout(substances);
  column->setContentsMargins(0, 0, 0, 0);
  auto* buttons = new QHBoxLayout;
  auto* show_all = new QPushButton("Show all");
  show_all->setObjectName("show_all");
  show_all->setToolTip("Make every substance visible");
  auto* hide_all = new QPushButton("Hide all");
  hide_all->setObjectName("hide_all");
  hide_all->setToolTip("Hide every substance (then show the ones wanted in the visible column)");
  connect(show_all, &QPushButton::clicked, this, [this] { set_all_visible(true); });
  connect(hide_all, &QPushButton::clicked, this, [this] { set_all_visible(false); });
  buttons->addWidget(show_all);
  buttons->addWidget(hide_all);
  // An atlas has hundreds of labels: the filter finds one by name or label number.
  auto* filter = new QLineEdit;
  filter->setObjectName("substance_filter");
  filter->setPlaceholderText("Filter: name or label");
  filter->setClearButtonEnabled(true);
  filter->setToolTip("Show only the substances whose name contains this, or whose label it is");
  connect(filter, &QLineEdit::textChanged, table_, &SubstanceTable::set_filter);
  buttons->addWidget(filter, 1);
  column->addLayout(buttons);
  column->addWidget(table_, 1);
  auto* dock = new QDockWidget("Substances (Table 1)");
  dock->setWidget(substances);
  addDockWidget(Qt::BottomDockWidgetArea, dock);
  connect(table_, &SubstanceTable::substancesEdited, this,
          [this](const std::vector<std::size_t>& rows, const std::vector<Substance>& values) {
            try {
              edit_substances(rows.size() == 1
                                  ? "the edit of one substance"
                                  : QString("the edit of %1 substances").arg(rows.size()),
                              [&] { model_->set_substances(rows, values); });
            } catch (const Error& e) {
              table_->refresh_rows(rows);  // the model refused: the rows show what it holds
              show_message(e.what(), 8000);
            }
          });
  connect(table_, &SubstanceTable::editRefused, this,
          [this](const QString& why) { show_message(why, 8000); });

  // Made now, not when a source starts: a widget added later re-lays the window out, and a
  // resized view is a new view for BSR. It does not stretch (with stretch it took the whole
  // bar and left the messages no room) and is never wider than a third of the window; the
  // whole text is in its tooltip and in the Tracking panel.
  tracking_label_ = new QLabel;
  tracking_label_->setObjectName("tracking_status");
  tracking_label_->setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Preferred);
  tracking_label_->setMaximumWidth(420);
  statusBar()->addPermanentWidget(tracking_label_, 0);
  tracking_panel_ = new TrackingPanel(tracking_->bridge());
  auto* tracking_dock = new QDockWidget("Tracking");
  tracking_dock->setObjectName("tracking_dock");
  tracking_dock->setWidget(tracking_panel_);
  addDockWidget(Qt::BottomDockWidgetArea, tracking_dock);
  tabifyDockWidget(dock, tracking_dock);
  dock->raise();
  // The rulers and fiducials, listed, each deletable.
  auto* measures = new QWidget;
  auto* measures_column = new QVBoxLayout(measures);
  measures_column->setContentsMargins(0, 0, 0, 0);
  measurements_ = new QListWidget;
  measurements_->setObjectName("measurements");
  measurements_->setSelectionMode(QAbstractItemView::ExtendedSelection);
  measurements_->setToolTip(
      "Rulers (length in mm, ends in LPS mm) and fiducials; the toolbar's Ruler and Fiducial "
      "modes add them");
  measures_column->addWidget(measurements_, 1);
  auto* measure_buttons = new QHBoxLayout;
  auto* remove = new QPushButton("Delete");
  remove->setObjectName("measurement_delete");
  remove->setToolTip("Delete the selected rulers and fiducials");
  auto* clear = new QPushButton("Clear all");
  clear->setObjectName("measurement_clear");
  clear->setToolTip("Delete every ruler and fiducial");
  measure_buttons->addWidget(remove);
  measure_buttons->addWidget(clear);
  measure_buttons->addStretch(1);
  measures_column->addLayout(measure_buttons);
  connect(remove, &QPushButton::clicked, this, [this] {
    // Rows are rulers then fiducials; delete from the last so the indices hold.
    std::vector<int> rows;
    for (const QListWidgetItem* it : measurements_->selectedItems())
      rows.push_back(measurements_->row(it));
    std::sort(rows.rbegin(), rows.rend());
    const int rulers = static_cast<int>(model_->rulers().size());
    for (int r : rows) {
      if (r < rulers) {
        model_->remove_ruler(static_cast<std::size_t>(r));
      } else {
        model_->remove_fiducial(static_cast<std::size_t>(r - rulers));
      }
    }
  });
  connect(clear, &QPushButton::clicked, this, [this] { model_->clear_measurements(); });
  connect(measurements_, &QListWidget::itemChanged, this, [this](QListWidgetItem* item) {
    const int f = measurements_->row(item) - static_cast<int>(model_->rulers().size());
    if (f < 0 || f >= static_cast<int>(model_->fiducials().size())) return;
    const std::string name = item->text().trimmed().toStdString();
    if (name == model_->fiducials()[static_cast<std::size_t>(f)].name) return;
    // Applied once the edit is done: renaming rebuilds the list, and the item being edited
    // must not go while it is still telling of its change.
    QMetaObject::invokeMethod(
        this,
        [this, f, name] {
          try {
            model_->rename_fiducial(static_cast<std::size_t>(f), name);
          } catch (const Error& e) {
            show_message(e.what(), 8000);
            show_measurements();  // back to the name held
          }
        },
        Qt::QueuedConnection);
  });
  auto* measures_dock = new QDockWidget("Measurements");
  measures_dock->setObjectName("measurements_dock");
  measures_dock->setWidget(measures);
  addDockWidget(Qt::BottomDockWidgetArea, measures_dock);
  tabifyDockWidget(dock, measures_dock);
  dock->raise();
  show_measurements();

  connect(tracking_panel_, &TrackingPanel::calibrateRequested, this,
          [this](const QString& prop) { calibrate_prop(prop.toStdString()); });
  connect(tracking_panel_, &TrackingPanel::clearCalibrationRequested, this,
          [this](const QString& prop) {
            tracking_->bridge().clear_calibration(prop.toStdString());
            tracking_panel_->refresh();
          });
}

void MainWindow::arrange_views() {
  for (QWidget* w : panes_) views_grid_->removeWidget(w);
  for (QWidget* w : slices_) views_grid_->removeWidget(w);
  for (int k = 0; k < 3; ++k) {
    views_grid_->setRowStretch(k, 0);
    views_grid_->setColumnStretch(k, 0);
  }
  const bool four_up = model_->layout() == app::Layout::FourUp;
  // Every pane's visibility first: a widget shown before it is placed would show at (0, 0).
  for (int i = 0; i < kViewCount; ++i) {
    panes_[i]->setVisible(model_->view_shown(static_cast<app::ViewId>(i)));
  }
  if (four_up) {
    // As ITK-SNAP: axial and sagittal above, coronal and the 3D view below.
    views_grid_->addWidget(slices_[static_cast<int>(app::SliceAxis::Axial)], 0, 0);
    views_grid_->addWidget(slices_[static_cast<int>(app::SliceAxis::Sagittal)], 0, 1);
    views_grid_->addWidget(slices_[static_cast<int>(app::SliceAxis::Coronal)], 1, 0);
    views_grid_->addWidget(panes_[kBsr], 1, 1);
    for (int k = 0; k < 2; ++k) {
      views_grid_->setRowStretch(k, 1);
      views_grid_->setColumnStretch(k, 1);
    }
  } else {
    // The methods side by side, in their order, each visible one an equal share.
    int column = 0;
    for (int i = 0; i < kViewCount; ++i) {
      if (!panes_[i]->isVisibleTo(views_area_)) continue;
      views_grid_->addWidget(panes_[i], 0, column);
      views_grid_->setColumnStretch(column++, 1);
    }
    views_grid_->setRowStretch(0, 1);
  }
  for (SlicePanel* s : slices_) s->setVisible(four_up);
}

void MainWindow::set_layout(app::Layout layout) { model_->set_layout(layout); }

SlicePanel* MainWindow::slice_view(app::SliceAxis axis) const {
  return slices_[static_cast<int>(axis)];
}

void MainWindow::show_measurements() {
  const QSignalBlocker block(measurements_);  // filling is not an edit
  measurements_->clear();
  const auto mm = [](const glm::dvec3& p) {
    return QString("%1, %2, %3").arg(p.x, 0, 'f', 1).arg(p.y, 0, 'f', 1).arg(p.z, 0, 'f', 1);
  };
  int n = 0;
  for (const app::Ruler& r : model_->rulers()) {
    measurements_->addItem(QString("Ruler %1: %2 mm  (%3 to %4 mm, LPS)")
                               .arg(++n)
                               .arg(r.length_mm(), 0, 'f', 1)
                               .arg(mm(r.a), mm(r.b)));
  }
  for (const app::Fiducial& f : model_->fiducials()) {
    // A fiducial's row is its name, to edit (a double click); its place is in the tooltip.
    auto* item = new QListWidgetItem(QString::fromStdString(f.name));
    item->setFlags(item->flags() | Qt::ItemIsEditable);
    item->setToolTip(QString("%1 at %2 mm (LPS); double-click to rename")
                         .arg(QString::fromStdString(f.name), mm(f.at)));
    measurements_->addItem(item);
  }
}

void MainWindow::show_readout(const QString& text) {
  readout_text_ = text.isEmpty() ? QString("pointer: off the slice") : "pointer: " + text;
  if (readout_label_->text() != readout_text_) {
    readout_label_->setText(readout_text_);
    readout_label_->setToolTip(readout_text_);
  }
}

void MainWindow::on_model_changed(const app::Change& change) {
  if (change.has(app::kSubstancesChanged)) table_->refresh_rows(change.substances);
  if (change.has(app::kViewsChanged) || change.has(app::kLayoutChanged)) arrange_views();
  if (change.has(app::kMeasurementsChanged)) show_measurements();
  if (change.has(app::kPointerModeChanged)) {
    for (std::size_t k = 0; k < pointer_actions_.size(); ++k) {
      if (!pointer_actions_[k]) continue;
      const QSignalBlocker block(pointer_actions_[k]);
      pointer_actions_[k]->setChecked(static_cast<int>(k) ==
                                      static_cast<int>(model_->pointer_mode()));
    }
  }
  if (change.has(app::kLayoutChanged)) {
    for (QAction* a : layout_actions_) {
      if (!a) continue;
      const QSignalBlocker block(a);
      a->setChecked(a->data().toInt() == static_cast<int>(model_->layout()));
    }
  }
  if (change.has(app::kViewsChanged)) {
    for (int i = 0; i < kViewCount; ++i) {
      const bool on = model_->view_visible(static_cast<app::ViewId>(i));
      if (view_actions_[i]) {
        const QSignalBlocker block(view_actions_[i]);
        view_actions_[i]->setChecked(on);
      }
    }
  }
  if (change.has(app::kClipChanged) && clip_action_) {
    const QSignalBlocker block(clip_action_);
    clip_action_->setChecked(model_->clip_enabled());
    for (QAction* a : cut_actions_) {
      const QSignalBlocker block_cut(a);
      a->setChecked(a->data().toInt() == static_cast<int>(model_->cut_extent()));
    }
  }
  if (change.has(app::kPropsChanged)) {
    for (int p = 0; p < app::kShownPropCount; ++p) {
      if (!prop_actions_[p]) continue;
      const QSignalBlocker block(prop_actions_[p]);
      prop_actions_[p]->setChecked(model_->prop_visible(static_cast<app::ShownProp>(p)));
    }
  }
  if (change.has(app::kViewOptionsChanged)) show_view_options();
  if (change.has(app::kSliceFillChanged) && slice_fill_) {
    const QSignalBlocker block(slice_fill_);
    slice_fill_->setValue(static_cast<int>(std::lround(100.0f * model_->slice_fill())));
  }
}

void MainWindow::update_status() {
  if (!view_set_) return;  // (the view set says so while it is being made)
  for (int i = 0; i < kViewCount; ++i) {
    panes_[i]->set_caption(QString::fromStdString(view_set_->caption(static_cast<app::ViewId>(i))));
  }
  const QString stages = QString::fromStdString(view_set_->stage_line());
  if (stages_label_ && stages_label_->text() != stages) {
    stages_label_->setText(stages);
    stages_label_->setToolTip(stages);
  }
  // The readout says what the pointer was over last: the BSR view (a new readout from the
  // view set) or a slice (show_readout).
  const QString readout = QString::fromStdString(view_set_->readout());
  if (readout != last_view_readout_) {
    last_view_readout_ = readout;
    readout_text_ = readout;
  }
  if (readout_label_ && readout_label_->text() != readout_text_) {
    readout_label_->setText(readout_text_);
    readout_label_->setToolTip(readout_text_);
  }
}

void MainWindow::show_message(const QString& text, int timeout_ms) {
  statusBar()->showMessage(text, timeout_ms);
}

void MainWindow::set_plane(const glm::dvec3& origin, const glm::dvec3& point1,
                           const glm::dvec3& point2) {
  model_->set_plane({origin, point1, point2});
}
void MainWindow::set_clip_enabled(bool on) { model_->set_clip_enabled(on); }
void MainWindow::set_substance(std::size_t index, const Substance& substance) {
  edit_substances("the edit of one substance", [&] { model_->set_substance(index, substance); });
}

void MainWindow::set_all_visible(bool visible) {
  std::vector<std::size_t> rows;
  std::vector<Substance> values;
  for (std::size_t i = 0; i < model_->substances().size(); ++i) {
    rows.push_back(i);
    values.push_back(model_->substances()[i]);
    values.back().visible = visible;
  }
  edit_substances(visible ? "Show all" : "Hide all", [&] { model_->set_substances(rows, values); });
}

namespace {

// One recorded edit of the substances: undo puts the rows back as they were, redo as the edit
// left them. The edit itself ran before the command was pushed (so a refused one is never
// recorded), hence the first redo, which QUndoStack::push calls, does nothing.
class SubstanceEdit : public QUndoCommand {
 public:
  SubstanceEdit(app::SceneModel& model, const QString& text, std::vector<std::size_t> rows,
                std::vector<Substance> before, std::vector<Substance> after)
      : QUndoCommand(text),
        model_(model),
        rows_(std::move(rows)),
        before_(std::move(before)),
        after_(std::move(after)) {}
  void undo() override { model_.set_substances(rows_, before_); }
  void redo() override {
    if (pushed_) {
      pushed_ = false;
      return;
    }
    model_.set_substances(rows_, after_);
  }

 private:
  app::SceneModel& model_;
  std::vector<std::size_t> rows_;
  std::vector<Substance> before_, after_;
  bool pushed_ = true;
};

}  // namespace

void MainWindow::edit_substances(const QString& what, const std::function<void()>& change) {
  const std::vector<Substance> before = model_->substances();
  change();
  const std::vector<Substance>& after = model_->substances();
  std::vector<std::size_t> rows;
  std::vector<Substance> old_values, new_values;
  for (std::size_t i = 0; i < after.size(); ++i) {
    if (app::same_substance(before[i], after[i])) continue;
    rows.push_back(i);
    old_values.push_back(before[i]);
    new_values.push_back(after[i]);
  }
  if (rows.empty()) return;
  undo_->push(new SubstanceEdit(*model_, what, std::move(rows), std::move(old_values),
                                std::move(new_values)));
}

void MainWindow::set_view_visible(int view, bool visible) {
  model_->set_view_visible(static_cast<app::ViewId>(view), visible);
  // Shown again: it renders now (a hidden view did no work and holds an old frame).
  if (visible) render_all();
}

bool MainWindow::view_visible(int view) const {
  return model_->view_visible(static_cast<app::ViewId>(view));
}

void MainWindow::set_plane_locked(bool locked) {
  view_set_->set_plane_locked(locked);
  if (lock_action_) {
    const QSignalBlocker block(lock_action_);
    lock_action_->setChecked(locked);
  }
}

void MainWindow::set_vtk_options(int view, const vtk::VtkViewOptions& options) {
  if (view != kRaycast && view != kSurface) {
    throw Error("viewer: view " + std::to_string(view) + " is not a VTK view");
  }
  model_->set_view_options(static_cast<app::ViewId>(view), options);
}
const vtk::VtkViewOptions& MainWindow::vtk_options(int view) const {
  return view_set_->vtk_options(static_cast<app::ViewId>(view));
}

void MainWindow::wait_for_views() {
  while (view_set_->rebuilds_pending()) {
    QCoreApplication::processEvents(QEventLoop::WaitForMoreEvents, 50);
  }
  // A pane's render window has no size until Qt first shows its widget (its GL context made):
  // a --screenshot of a small volume, whose VTK views built before that, read a 0x0 BSR
  // window ("the window has no pixels") for 128x128x16 label maps at 0.5/0.5/5 and other
  // spacings (2026-12-25). Wait for every shown pane, for at most 10 s.
  QElapsedTimer waited;
  waited.start();
  const auto sized = [this] {
    for (ViewPane* pane : panes_) {
      const int* size = pane->window()->GetSize();
      if (pane->isVisible() && (size[0] <= 0 || size[1] <= 0)) return false;
    }
    return true;
  };
  while (!sized() && waited.elapsed() < 10000) {
    QCoreApplication::processEvents(QEventLoop::WaitForMoreEvents, 50);
  }
}

void MainWindow::render_all() { view_set_->render_all(); }
void MainWindow::fit_camera() { view_set_->fit_camera(); }
void MainWindow::show_standard_view(app::StandardView view) {
  model_->set_camera(model_->standard_camera(view));
}
void MainWindow::reset_plane() { model_->set_plane(model_->default_plane()); }
QString MainWindow::describe_pixel(int x, int y) const {
  return QString::fromStdString(view_set_->describe_pixel(x, y));
}
QString MainWindow::readout() const { return readout_label_->text(); }
QString MainWindow::caption(int view) const { return panes_[view]->caption(); }
QString MainWindow::stage_line() const { return stages_label_->text(); }
const Frame& MainWindow::slice() const { return slice_panel_->slice(); }
const Frame& MainWindow::bsr_frame() const { return view_set_->bsr_frame(); }
const Stats& MainWindow::bsr_stats() const { return view_set_->bsr_renderer().stats(); }
const bsr::Renderer& MainWindow::bsr_renderer() const { return view_set_->bsr_renderer(); }
vtkCamera* MainWindow::camera() const { return view_set_->camera(); }
vtkPlaneWidget* MainWindow::plane_widget(int view) const {
  return view_set_->plane_widget(static_cast<app::ViewId>(view));
}
vtkRenderWindow* MainWindow::render_window(int view) const {
  return view_set_->render_window(static_cast<app::ViewId>(view));
}
vtkRenderer* MainWindow::view_renderer(int view) const {
  return view_set_->view_renderer(static_cast<app::ViewId>(view));
}

}  // namespace bsr::gui
