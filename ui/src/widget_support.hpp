// Small helpers the panels share (private to probecal::ui).
#pragma once

#include <QComboBox>
#include <QHeaderView>
#include <QScrollBar>
#include <QString>
#include <QTableWidget>

#include "probecal/calibration/probe_store.hpp"

namespace probecal::ui {

// A message in the panels' error style (red), escaped for rich text.
inline QString ErrorHtml(const QString& message) {
  return QStringLiteral("<span style='color:#c00000'>%1</span>").arg(message.toHtmlEscaped());
}

// Fills an editable probe combo box with the library's probes, keeping the text typed (or, when
// there was none, `fallback`, or with no fallback the library's first probe: issue 20, the Fit
// panel started empty). The error names the library.
inline Status FillProbeNames(QComboBox* box, const QString& store_path, const QString& fallback) {
  auto store = calibration::ProbeStore::Open(store_path.toStdString());
  if (!store) return std::unexpected(store.error());
  const QString current = box->currentText();
  box->clear();
  if (auto probes = store->ListProbes()) {
    for (const auto& p : *probes) box->addItem(QString::fromStdString(p.name));
  }
  const QString first = box->count() > 0 ? box->itemText(0) : QString();
  box->setCurrentText(!current.isEmpty() ? current : !fallback.isEmpty() ? fallback : first);
  return {};
}

// A table at least as wide as its columns (contents and headers) with a vertical scroll bar,
// so that its layout gives it that width rather than a horizontal scroll bar and elided text
// (issue 20: the library's "created" columns). Call after filling it.
inline void WidenToContents(QTableWidget* table) {
  table->resizeColumnsToContents();
  const int width = table->horizontalHeader()->length() + table->verticalHeader()->width() +
                    2 * table->frameWidth() + table->verticalScrollBar()->sizeHint().width() + 2;
  table->setMinimumWidth(width);
}

}  // namespace probecal::ui
