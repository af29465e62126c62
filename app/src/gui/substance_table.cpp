#include "substance_table.hpp"

#include <QApplication>
#include <QColor>
#include <QColorDialog>
#include <QHeaderView>
#include <QMouseEvent>
#include <QStringList>

#include <algorithm>
#include <set>

#include "bsr/error.hpp"

namespace bsr::gui {

namespace {

const char* const kHeaders[SubstanceTable::kColumnCount] = {
    "name",    "label", "voxels", "ml", "colour", "surface", "visible", "permeable",
    "opacity", "Ia",    "kd",     "ks", "n",      "center",  "window"};

// What each column means (the paper's Table 1, in its words where it has them), shown as the
// header's tooltip.
const char* const kHeaderTips[SubstanceTable::kColumnCount] = {
    "The substance's name (from the file's segment names, or a colour table)",
    "The label value its voxels carry in the label map",
    "How many voxels carry the substance's label",
    "The substance's volume in millilitres: its voxels times the voxel's volume",
    "Colour, red, green and blue (#rrggbb): the substance's RGB vector. Double-click to pick "
    "one",
    "Surface character: rough, normal or smooth, the gradient estimator used for its normals",
    "Visibility: whether the substance is drawn at all (yes or no)",
    "Permeability: whether the clip plane cuts through the substance (yes) or leaves it whole "
    "(no)",
    "Opacity, alpha, 0 to 1: 0 a transparent substance, 1 fully opaque",
    "Ambient lighting, Ia, 0 to 1: constant light intensity added to the light reflected off "
    "the surface",
    "Diffuse reflectivity, kd, 0 to 1: the degree that the substance is a perfect diffuser of "
    "incident light",
    "Specular reflectivity, ks, 0 to 1: the degree that the substance is mirror-like",
    "Specular exponent, n: the higher, the smaller and sharper the highlight",
    "Center, 0 to 1: the image intensity mapped to the display's middle intensity, where the "
    "cut shows the original intensities",
    "Window, 0 to 1: the width of image intensities mapped to the display's intensity gamut"};

QString colour_text(const glm::vec3& c) {
  return QColor::fromRgbF(c.r, c.g, c.b).name();  // #rrggbb
}

QString number(float x) { return QString::number(static_cast<double>(x), 'g', 4); }

bool parse_bool(const QString& t, bool* out) {
  const QString s = t.trimmed().toLower();
  if (s == "yes" || s == "true" || s == "1" || s == "on") return *out = true, true;
  if (s == "no" || s == "false" || s == "0" || s == "off") return *out = false, true;
  return false;
}

}  // namespace

SubstanceTable::SubstanceTable(const app::SceneModel& model, std::vector<std::size_t> voxel_counts,
                               QWidget* parent)
    : QTableWidget(static_cast<int>(model.substances().size()), kColumnCount, parent),
      model_(model) {
  QStringList headers;
  for (const char* h : kHeaders) headers << h;
  setHorizontalHeaderLabels(headers);
  for (int c = 0; c < kColumnCount; ++c) horizontalHeaderItem(c)->setToolTip(kHeaderTips[c]);
  setSelectionBehavior(QAbstractItemView::SelectItems);
  setSelectionMode(QAbstractItemView::ExtendedSelection);
  filling_ = true;
  const glm::dvec3& sp = model.volume().spacing;
  const double voxel_ml = sp.x * sp.y * sp.z / 1000.0;  // mm^3 to ml
  for (int r = 0; r < rowCount(); ++r) {
    fill_row(r);
    auto* voxels = new QTableWidgetItem(
        r < static_cast<int>(voxel_counts.size()) ? QString::number(voxel_counts[r]) : "");
    voxels->setFlags(voxels->flags() & ~Qt::ItemIsEditable);
    setItem(r, kVoxels, voxels);
    auto* label = new QTableWidgetItem(
        QString::number(model.substances()[static_cast<std::size_t>(r)].label));
    label->setFlags(label->flags() & ~Qt::ItemIsEditable);
    setItem(r, kLabel, label);
    auto* ml = new QTableWidgetItem(
        r < static_cast<int>(voxel_counts.size())
            ? QString::number(static_cast<double>(voxel_counts[r]) * voxel_ml, 'f', 2)
            : "");
    ml->setFlags(ml->flags() & ~Qt::ItemIsEditable);
    setItem(r, kMillilitres, ml);
  }
  filling_ = false;
  horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  horizontalHeader()->setSortIndicatorShown(true);
  horizontalHeader()->setSortIndicator(-1, Qt::AscendingOrder);  // file order: none shown
  horizontalHeader()->setSectionsClickable(true);
  // A click flips the header's indicator (ascending first, then reversed), then says which
  // section it was.
  connect(horizontalHeader(), &QHeaderView::sectionClicked, this, [this](int c) {
    sort_by(static_cast<Column>(c), horizontalHeader()->sortIndicatorOrder());
  });
  connect(this, &QTableWidget::itemChanged, this, &SubstanceTable::on_item_changed);
}

void SubstanceTable::sort_by(Column column, Qt::SortOrder order) {
  // Rows are reordered on screen only (the vertical header's visual order): row r stays
  // substance r, so edits, the filter and the model's notices keep their rows.
  const std::vector<Substance>& subs = model_.substances();
  std::vector<int> rows(static_cast<std::size_t>(rowCount()));
  for (int r = 0; r < rowCount(); ++r) rows[static_cast<std::size_t>(r)] = r;
  auto numeric = [&](int r, double* out) {
    bool ok = false;
    *out = item(r, column)->text().toDouble(&ok);
    return ok;
  };
  auto less = [&](int a, int b) {
    double x = 0.0;
    double y = 0.0;
    if (column == kVisible || column == kPermeable) {
      const bool p = column == kVisible ? subs[static_cast<std::size_t>(a)].visible
                                        : subs[static_cast<std::size_t>(a)].permeable;
      const bool q = column == kVisible ? subs[static_cast<std::size_t>(b)].visible
                                        : subs[static_cast<std::size_t>(b)].permeable;
      if (p != q) return !p;  // no before yes
    } else if (column == kColour) {
      const QColor p = item(a, kColour)->background().color();
      const QColor q = item(b, kColour)->background().color();
      if (p.hueF() != q.hueF()) return p.hueF() < q.hueF();  // by hue: like colours together
    } else if (column != kName && column != kCharacter && numeric(a, &x) && numeric(b, &y)) {
      if (x != y) return x < y;
    } else {
      const int c = QString::localeAwareCompare(item(a, column)->text(), item(b, column)->text());
      if (c != 0) return c < 0;
    }
    return subs[static_cast<std::size_t>(a)].label <
           subs[static_cast<std::size_t>(b)].label;  // ties by label, so an order is one order
  };
  std::stable_sort(rows.begin(), rows.end(), [&](int a, int b) {
    return order == Qt::AscendingOrder ? less(a, b) : less(b, a);
  });
  QHeaderView* v = verticalHeader();
  for (int at = 0; at < static_cast<int>(rows.size()); ++at) {
    v->moveSection(v->visualIndex(rows[static_cast<std::size_t>(at)]), at);
  }
  horizontalHeader()->setSortIndicator(column, order);
}

std::vector<int> SubstanceTable::rows_on_screen() const {
  std::vector<int> out;
  for (int at = 0; at < rowCount(); ++at) {
    const int r = verticalHeader()->logicalIndex(at);
    if (!isRowHidden(r)) out.push_back(r);
  }
  return out;
}

void SubstanceTable::choose_colour(int row) {
  if (row < 0 || row >= rowCount()) return;
  const Substance& s = model_.substances()[static_cast<std::size_t>(row)];
  const QColor now = QColor::fromRgbF(s.colour.r, s.colour.g, s.colour.b);
  const QColor picked =
      colour_chooser_
          ? colour_chooser_(now)
          : QColorDialog::getColor(now, this, "Colour of " + QString::fromStdString(s.name));
  if (!picked.isValid() || picked == now) return;  // cancelled, or the same colour
  edit(row, kColour, picked.name());
}

void SubstanceTable::fill_row(int row) {
  const Substance& s = model_.substances()[static_cast<std::size_t>(row)];
  auto set = [&](Column c, const QString& text) {
    QTableWidgetItem* it = item(row, c);
    if (!it) {
      it = new QTableWidgetItem();
      setItem(row, c, it);
    }
    it->setText(text);
  };
  const bool was = filling_;
  filling_ = true;
  set(kName, QString::fromStdString(s.name));
  set(kColour, colour_text(s.colour));
  item(row, kColour)->setBackground(QColor::fromRgbF(s.colour.r, s.colour.g, s.colour.b));
  set(kCharacter, to_string(s.character));
  set(kVisible, s.visible ? "yes" : "no");
  set(kPermeable, s.permeable ? "yes" : "no");
  // Visible and permeable are check boxes too (a click toggles; typing yes or no still works).
  for (const Column c : {kVisible, kPermeable}) {
    QTableWidgetItem* it = item(row, c);
    it->setFlags(it->flags() | Qt::ItemIsUserCheckable);
    it->setCheckState((c == kVisible ? s.visible : s.permeable) ? Qt::Checked : Qt::Unchecked);
  }
  set(kOpacity, number(s.opacity));
  set(kAmbient, number(s.ambient));
  set(kDiffuse, number(s.diffuse));
  set(kSpecular, number(s.specular));
  set(kExponent, number(s.specular_exponent));
  set(kCenter, number(s.center));
  set(kWindow, number(s.window));
  filling_ = was;
}

bool SubstanceTable::apply(Substance& s, Column column, const QString& text,
                           QString* reason) const {
  bool ok = true;
  const float x = text.trimmed().toFloat(&ok);
  switch (column) {
    case kName:
      s.name = text.toStdString();
      return true;
    case kColour: {
      const QColor c(text.trimmed());
      if (!c.isValid()) {
        *reason = "colour '" + text + "' is not #rrggbb or a colour name";
        return false;
      }
      s.colour = {static_cast<float>(c.redF()), static_cast<float>(c.greenF()),
                  static_cast<float>(c.blueF())};
      break;
    }
    case kCharacter: {
      const QString t = text.trimmed().toLower();
      if (t == "rough") {
        s.character = SurfaceCharacter::Rough;
      } else if (t == "normal") {
        s.character = SurfaceCharacter::Normal;
      } else if (t == "smooth") {
        s.character = SurfaceCharacter::Smooth;
      } else {
        *reason = "surface '" + text + "' is not rough, normal or smooth";
        return false;
      }
      break;
    }
    case kVisible:
    case kPermeable: {
      bool b = false;
      if (!parse_bool(text, &b)) {
        *reason = QString(kHeaders[column]) + " '" + text + "' is not yes or no";
        return false;
      }
      (column == kVisible ? s.visible : s.permeable) = b;
      break;
    }
    default: {
      if (!ok) {
        *reason = QString(kHeaders[column]) + " '" + text + "' is not a number";
        return false;
      }
      float* fields[] = {&s.opacity,           &s.ambient, &s.diffuse, &s.specular,
                         &s.specular_exponent, &s.center,  &s.window};
      *fields[column - kOpacity] = x;
      break;
    }
  }
  try {
    s.validate();
  } catch (const Error& e) {
    *reason = e.what();
    return false;
  }
  return true;
}

void SubstanceTable::set_filter(const QString& text) {
  filter_ = text.trimmed();
  clearSelection();
  bool is_number = false;
  const uint label = filter_.toUInt(&is_number);
  const std::vector<Substance>& subs = model_.substances();
  for (int r = 0; r < rowCount(); ++r) {
    const Substance& s = subs[static_cast<std::size_t>(r)];
    const bool shown = filter_.isEmpty() ||
                       QString::fromStdString(s.name).contains(filter_, Qt::CaseInsensitive) ||
                       (is_number && s.label == label);
    setRowHidden(r, !shown);
  }
}

void SubstanceTable::refresh_rows(const std::vector<std::size_t>& rows) {
  for (std::size_t r : rows) {
    if (r < static_cast<std::size_t>(rowCount())) fill_row(static_cast<int>(r));
  }
}

void SubstanceTable::mousePressEvent(QMouseEvent* event) {
  // A plain press on a cell of a selection of several collapses the selection to that cell
  // (QAbstractItemView's rule), and it is the first half of a double click: keep what it
  // collapsed, for mouseDoubleClickEvent.
  pressed_selection_ = QItemSelection();
  const QModelIndex index = indexAt(event->pos());
  if (event->button() == Qt::LeftButton && event->modifiers() == Qt::NoModifier &&
      index.isValid() && selectionModel()->isSelected(index) &&
      selectionModel()->selectedIndexes().size() > 1) {
    pressed_selection_ = selectionModel()->selection();
    pressed_at_.start();
  }
  QTableWidget::mousePressEvent(event);
}

void SubstanceTable::mouseDoubleClickEvent(QMouseEvent* event) {
  const QModelIndex index = indexAt(event->pos());
  if (event->button() == Qt::LeftButton && index.isValid() && !pressed_selection_.isEmpty() &&
      pressed_selection_.contains(index) &&
      pressed_at_.elapsed() <= QApplication::doubleClickInterval()) {
    // The double click edits the selection the first click collapsed: restore it, make the
    // clicked cell current without touching the selection, and open its editor.
    selectionModel()->select(pressed_selection_, QItemSelectionModel::ClearAndSelect);
    selectionModel()->setCurrentIndex(index, QItemSelectionModel::NoUpdate);
    pressed_selection_ = QItemSelection();
    if (index.column() == kColour) {
      choose_colour(index.row());
    } else if (index.flags() & Qt::ItemIsEditable) {
      QAbstractItemView::edit(index);
    }
    event->accept();
    return;
  }
  if (event->button() == Qt::LeftButton && index.isValid() && index.column() == kColour) {
    // The colour cell opens a colour picker (typing #rrggbb or a name still works).
    choose_colour(index.row());
    event->accept();
    return;
  }
  QTableWidget::mouseDoubleClickEvent(event);
}

void SubstanceTable::edit(int row, Column column, const QString& text) {
  item(row, column)->setText(text);  // itemChanged applies it
}

void SubstanceTable::on_item_changed(QTableWidgetItem* changed) {
  if (filling_ || !changed) return;
  const int row = changed->row();
  const auto column = static_cast<Column>(changed->column());
  if (column == kLabel || column == kVoxels || column == kMillilitres) return;
  QString text = changed->text();
  if (column == kVisible || column == kPermeable) {
    // A check box that no longer shows the model's value was clicked; otherwise the text was
    // typed.
    const Substance& now = model_.substances()[static_cast<std::size_t>(row)];
    const bool held = column == kVisible ? now.visible : now.permeable;
    const bool checked = changed->checkState() == Qt::Checked;
    if (checked != held) text = checked ? "yes" : "no";
  }
  // The edited row, and every other selected row in the same column with it.
  std::set<int> rows = {row};
  if (changed->isSelected()) {
    for (const QTableWidgetItem* it : selectedItems()) {
      if (it->column() == column) rows.insert(it->row());
    }
  }
  std::vector<std::size_t> edited;
  std::vector<Substance> values;
  for (int r : rows) {
    const auto i = static_cast<std::size_t>(r);
    Substance s = model_.substances()[i];
    QString reason;
    if (!apply(s, column, text, &reason)) {
      fill_row(r);
      emit editRefused(QString::fromStdString(model_.substances()[i].name) + ": " + reason);
      continue;
    }
    edited.push_back(i);
    values.push_back(s);
  }
  // The cell shows what was typed until the model takes it; refresh_rows then shows the
  // model's value, and a row the model refuses goes back.
  if (!edited.empty()) emit substancesEdited(edited, values);
  for (std::size_t i : edited) fill_row(static_cast<int>(i));
}

}  // namespace bsr::gui
