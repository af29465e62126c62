#pragma once
#include <QTableWidget>

#include <vector>

#include "bsr/substance.hpp"

namespace bsr::gui {

// Every property of the paper's Table 1 per substance, plus name and voxel count, one row
// each. Editing a cell validates the value and emits substanceEdited for its row, or for
// every selected row when the edited one is among several selected (many labels are common).
// A value that does not validate is put back, and the reason is emitted as editRefused.
class SubstanceTable : public QTableWidget {
  Q_OBJECT

 public:
  enum Column {
    kName,
    kVoxels,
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

  SubstanceTable(std::vector<Substance> substances, std::vector<std::size_t> voxel_counts,
                 QWidget* parent = nullptr);

  const std::vector<Substance>& substances() const { return substances_; }
  // Replaces every row's values (a loaded session); emits nothing.
  void set_substances(const std::vector<Substance>& substances);
  // Sets one cell's text as a user would, then applies it (tests drive the table this way).
  void edit(int row, Column column, const QString& text);

 signals:
  void substanceEdited(int row, const bsr::Substance& substance);
  void editRefused(const QString& reason);

 private:
  void fill_row(int row);
  void on_item_changed(QTableWidgetItem* item);
  bool apply(Substance& s, Column column, const QString& text, QString* reason) const;

  std::vector<Substance> substances_;
  bool filling_ = false;
};

}  // namespace bsr::gui
