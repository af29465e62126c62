#pragma once
#include <QColor>
#include <QElapsedTimer>
#include <QItemSelection>
#include <QTableWidget>

#include <functional>
#include <utility>
#include <vector>

#include "bsr/substance.hpp"
#include "model/scene_model.hpp"

namespace bsr::gui {

// Every property of the paper's Table 1 per substance, plus name, label, voxel count and volume,
// one row each, as the scene model holds them (the table keeps no copy). Editing a cell validates
// the value and emits substancesEdited for its row, or for every selected row when the edited one
// is among several selected (many labels are common); the owner applies the edit to the model,
// and refresh_rows shows what the model then holds. A value that does not validate is put
// back, and the reason is emitted as editRefused. A double click on a cell of a selection of
// several keeps the selection, so the value typed goes to every selected row.
class SubstanceTable : public QTableWidget {
  Q_OBJECT

 public:
  enum Column {
    kName,
    kLabel,
    kVoxels,
    kMillilitres,
    kColour,
    kCharacter,
    kVisible,
    kPermeable,
    kOpacity,
    kAmbient,
    kDiffuse,
    kSpecular,
    kExponent,
    kCenter,
    kWindow,
    kColumnCount
  };

  SubstanceTable(const app::SceneModel& model, std::vector<std::size_t> voxel_counts,
                 QWidget* parent = nullptr);

  const std::vector<Substance>& substances() const { return model_.substances(); }
  // Shows the model's values in these rows (after the model changed); emits nothing.
  void refresh_rows(const std::vector<std::size_t>& rows);
  // Sets one cell's text as a user would, then applies it (tests drive the table this way).
  void edit(int row, Column column, const QString& text);
  // Shows only the rows whose name contains `text` (any case) or whose label is the number
  // `text`; empty shows all. Rows keep their places (row r is substance r), and the selection
  // is cleared, so an edit never reaches a row the filter hides.
  void set_filter(const QString& text);
  // Orders the rows on screen by a column (a header click does it, a second click reverses);
  // ties go by label. Only the view's order changes: row r is still substance r.
  void sort_by(Column column, Qt::SortOrder order);
  // The rows shown, top to bottom.
  std::vector<int> rows_on_screen() const;
  // Opens a colour picker on the row's colour (a double click on its colour cell does it); the
  // colour picked is an edit of the colour cell, so it goes to every selected row with it.
  void choose_colour(int row);
  // What choose_colour asks for the colour (tests answer without a dialog); an invalid
  // colour is a cancel. Default: QColorDialog.
  void set_colour_chooser(std::function<QColor(const QColor&)> chooser) {
    colour_chooser_ = std::move(chooser);
  }

 signals:
  // Rows ascending; values[k] is what rows[k] becomes.
  void substancesEdited(const std::vector<std::size_t>& rows,
                        const std::vector<bsr::Substance>& values);
  void editRefused(const QString& reason);

 protected:
  void mousePressEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;

 private:
  void fill_row(int row);
  void on_item_changed(QTableWidgetItem* item);
  bool apply(Substance& s, Column column, const QString& text, QString* reason) const;

  const app::SceneModel& model_;
  QString filter_;
  bool filling_ = false;
  std::function<QColor(const QColor&)> colour_chooser_;
  // The selection a plain press on one of its cells collapsed, kept for the double click
  // that may follow within the platform's double-click interval.
  QItemSelection pressed_selection_;
  QElapsedTimer pressed_at_;
};

}  // namespace bsr::gui
