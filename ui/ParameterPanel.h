#pragma once

#include <string>
#include <vector>

#include <QString>
#include <QWidget>

#include "params/ParameterTable.h"
#include "runtime/Worker.h"
#include "ui/MetaTypes.h"

namespace lasergrasp::ui {

/// Editors for every row of core::parameterTable(), generated from the table: one group box per
/// key prefix ("sim", "sim.noise", "cloud", ...), one editor per row (check box, spin box, combo
/// box, line edit) with the row's range, unit and doc. Load, Save and Defaults buttons use the
/// core's JSON format; a file that fails to load changes nothing.
class ParameterPanel : public QWidget {
    Q_OBJECT
public:
    explicit ParameterPanel(QWidget* parent = nullptr);

    /// The values the editors show.
    const core::ParameterSet& parameters() const { return values_; }
    /// Shows a set in the editors; emits parametersChanged when it differs from the current one.
    void setParameters(const core::ParameterSet& params);

    /// Loads a JSON parameter file into the editors; on failure returns false with the reason in
    /// `error` and keeps the current values.
    bool loadFile(const QString& path, QString* error);
    /// Saves the current values as JSON; on failure returns false with the reason in `error`.
    bool saveFile(const QString& path, QString* error);

    /// The editor of a table key (QCheckBox, QSpinBox, QDoubleSpinBox, QComboBox or QLineEdit);
    /// null for an unknown key.
    QWidget* editor(const std::string& key) const;
    /// Number of editors (one per table row).
    int editorCount() const { return int(editors_.size()); }

    /// Decimals a QDoubleSpinBox needs for a row: enough for the range's resolution, the bounds
    /// and the default value, at most 6.
    static int decimalsFor(const core::ParameterSpec& spec);

signals:
    /// The user changed a value, or a set was loaded or reset.
    void parametersChanged(const lasergrasp::core::ParameterSet& params);
    /// A load or save result for the log.
    void logMessage(lasergrasp::core::MessageLevel level, const QString& text);

private:
    QWidget* makeEditor(std::size_t row);
    /// Range, unit suffix and change signal of a row's QSpinBox or QDoubleSpinBox.
    template <typename Box>
    Box* spinBox(std::size_t row, Box* box);
    void showValue(std::size_t row);
    void userChanged(std::size_t row, const core::ParameterValue& value);
    void onLoad();
    void onSave();
    void onDefaults();

    core::ParameterSet values_;
    std::vector<QWidget*> editors_;  ///< parallel to core::parameterTable()
};

}  // namespace lasergrasp::ui
