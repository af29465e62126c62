#include "tracking_panel.hpp"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSizePolicy>
#include <QTableWidget>
#include <QVBoxLayout>

namespace bsr::gui {

namespace {

enum Column { kProp, kSource, kStatus, kRate, kLatency, kCalibration, kActions, kColumns };

}  // namespace

TrackingPanel::TrackingPanel(const vtk::TrackerBridge& bridge, QWidget* parent)
    : QWidget(parent), bridge_(bridge) {
  auto* layout = new QVBoxLayout(this);
  sources_ = new QLabel("No tracking source (see the Tracking menu)");
  sources_->setWordWrap(true);
  layout->addWidget(sources_);
  table_ = new QTableWidget(0, kColumns);
  table_->setHorizontalHeaderLabels(
      {"Prop", "Source", "Status", "Rate (Hz)", "Latency (ms)", "Calibration", ""});
  table_->verticalHeader()->hide();
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  layout->addWidget(table_);
  auto* hint = new QLabel(
      "To calibrate a prop, hold it in its reference pose (head upright, plate coronal "
      "through the centre, wand at rest) and press Calibrate.");
  hint->setWordWrap(true);
  layout->addWidget(hint);
  for (const char* prop : {"head", "plane", "wand"}) row_of(prop);
  // What the panel reads changes a few times a second: it must never resize the window
  // (a resized view is a new view for BSR).
  setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  table_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
}

void TrackingPanel::set_sources(const QStringList& sources) {
  sources_->setText(sources.isEmpty() ? "No tracking source (see the Tracking menu)"
                                      : "Sources: " + sources.join("; "));
}

int TrackingPanel::row_of(const QString& prop) {
  for (int r = 0; r < table_->rowCount(); ++r) {
    if (table_->item(r, kProp)->text() == prop) return r;
  }
  const int r = table_->rowCount();
  table_->insertRow(r);
  for (int c = 0; c < kActions; ++c) table_->setItem(r, c, new QTableWidgetItem);
  table_->item(r, kProp)->setText(prop);
  table_->item(r, kStatus)->setText("no pose yet");
  auto* actions = new QWidget;
  auto* row = new QHBoxLayout(actions);
  row->setContentsMargins(0, 0, 0, 0);
  auto* calibrate = new QPushButton("Calibrate");
  calibrate->setObjectName("calibrate_" + prop);
  auto* clear = new QPushButton("Clear");
  clear->setObjectName("clear_" + prop);
  row->addWidget(calibrate);
  row->addWidget(clear);
  connect(calibrate, &QPushButton::clicked, this, [this, prop] { emit calibrateRequested(prop); });
  connect(clear, &QPushButton::clicked, this,
          [this, prop] { emit clearCalibrationRequested(prop); });
  table_->setCellWidget(r, kActions, actions);
  return r;
}

void TrackingPanel::refresh() {
  const auto status = bridge_.status();
  const auto calibrations = bridge_.calibrations();
  for (const auto& s : status) {
    const int r = row_of(QString::fromStdString(s.prop));
    table_->item(r, kSource)->setText(QString::fromStdString(s.source));
    QString text = tracking::to_string(s.status);
    if (s.status == tracking::PoseStatus::Stale) {
      text += QString(" (%1 s)").arg(s.age_s, 0, 'f', 1);
    }
    if (s.refused > 0) text += QString(", %1 refused").arg(s.refused);
    auto* item = table_->item(r, kStatus);
    item->setText(text);
    const bool held =
        s.status == tracking::PoseStatus::Stale || s.status == tracking::PoseStatus::Lost;
    item->setForeground(held ? QColor(200, 110, 0) : palette().color(QPalette::Text));
    table_->item(r, kRate)->setText(QString::number(s.rate_hz, 'f', 1));
    table_->item(r, kLatency)->setText(QString::number(s.latency_ms, 'f', 1));
  }
  for (int r = 0; r < table_->rowCount(); ++r) {
    const std::string prop = table_->item(r, kProp)->text().toStdString();
    table_->item(r, kCalibration)->setText(calibrations.count(prop) ? "calibrated" : "none");
  }
}

}  // namespace bsr::gui
