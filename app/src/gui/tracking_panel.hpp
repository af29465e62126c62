#pragma once
#include <QString>
#include <QStringList>
#include <QWidget>

#include "bsr_vtk/tracker_bridge.hpp"

class QLabel;
class QTableWidget;

namespace bsr::gui {

// The tracking status panel: the sources, and per prop its source, status (stale and lost
// ones marked), rate, latency and calibration, with the calibration step: hold the prop in
// its reference pose and press Calibrate.
class TrackingPanel : public QWidget {
  Q_OBJECT

 public:
  explicit TrackingPanel(const vtk::TrackerBridge& bridge, QWidget* parent = nullptr);
  void set_sources(const QStringList& sources);
  // Reads the bridge's status into the table (the window calls it a few times a second).
  void refresh();
  QTableWidget* table() const { return table_; }

 signals:
  void calibrateRequested(const QString& prop);
  void clearCalibrationRequested(const QString& prop);

 private:
  int row_of(const QString& prop);

  const vtk::TrackerBridge& bridge_;
  QLabel* sources_ = nullptr;
  QTableWidget* table_ = nullptr;
};

}  // namespace bsr::gui
