#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLineEdit>
#include <QSignalSpy>
#include <QSpinBox>

#include "ui/ParameterPanel.h"

namespace lasergrasp::ui {
namespace {

namespace fs = std::filesystem;
using core::ParameterSpec;
using core::ParameterType;

/// The first table row of a type; the tests follow the table rather than naming keys.
const ParameterSpec* firstOfType(ParameterType type) {
    for (const auto& spec : core::parameterTable()) {
        if (spec.type == type) return &spec;
    }
    return nullptr;
}

fs::path scratchFile(const std::string& name) {
    const fs::path dir = fs::path(::testing::TempDir()) / "lasergrasp_parameter_panel";
    fs::create_directories(dir);
    fs::remove(dir / name);
    return dir / name;
}

core::ParameterSet emitted(const QSignalSpy& spy) {
    return spy.last().at(0).value<core::ParameterSet>();
}

TEST(ParameterPanelTest, HasOneEditorOfTheRightKindPerTableRow) {
    ParameterPanel panel;
    const auto& table = core::parameterTable();
    ASSERT_EQ(panel.editorCount(), int(table.size()));
    for (const auto& spec : table) {
        SCOPED_TRACE(spec.key);
        QWidget* editor = panel.editor(spec.key);
        ASSERT_NE(editor, nullptr);
        EXPECT_TRUE(panel.isAncestorOf(editor));
        EXPECT_TRUE(editor->toolTip().contains(QString::fromStdString(spec.doc).toHtmlEscaped()));
        switch (spec.type) {
            case ParameterType::Bool:
                EXPECT_NE(qobject_cast<QCheckBox*>(editor), nullptr);
                break;
            case ParameterType::Int: {
                auto* box = qobject_cast<QSpinBox*>(editor);
                ASSERT_NE(box, nullptr);
                EXPECT_EQ(box->minimum(), int(spec.min));
                EXPECT_EQ(box->maximum(), int(spec.max));
                break;
            }
            case ParameterType::Double: {
                auto* box = qobject_cast<QDoubleSpinBox*>(editor);
                ASSERT_NE(box, nullptr);
                EXPECT_DOUBLE_EQ(box->minimum(), spec.min);
                EXPECT_DOUBLE_EQ(box->maximum(), spec.max);
                // The default must show exactly, or the editor would misstate it.
                const double shown = box->value();
                EXPECT_NEAR(shown, std::get<double>(spec.defaultValue), 1e-9);
                if (!spec.unit.empty()) {
                    EXPECT_TRUE(box->suffix().contains(spec.unit.c_str()));
                }
                break;
            }
            case ParameterType::Choice: {
                auto* box = qobject_cast<QComboBox*>(editor);
                ASSERT_NE(box, nullptr);
                ASSERT_EQ(box->count(), int(spec.choices.size()));
                for (int i = 0; i < box->count(); ++i) {
                    EXPECT_EQ(box->itemText(i).toStdString(), spec.choices[std::size_t(i)]);
                }
                break;
            }
            case ParameterType::Text: {
                auto* line = qobject_cast<QLineEdit*>(editor);
                ASSERT_NE(line, nullptr);
                EXPECT_EQ(line->text().toStdString(), std::get<std::string>(spec.defaultValue));
                break;
            }
        }
    }
    EXPECT_EQ(panel.editor("no.such.key"), nullptr);
}

TEST(ParameterPanelTest, AnEditedValueIsEmittedAndRoundTripsThroughAFile) {
    const ParameterSpec* spec = firstOfType(ParameterType::Double);
    ASSERT_NE(spec, nullptr);
    ParameterPanel panel;
    QSignalSpy spy(&panel, &ParameterPanel::parametersChanged);
    auto* box = qobject_cast<QDoubleSpinBox*>(panel.editor(spec->key));
    const double step = std::pow(10.0, -box->decimals());
    const double value = std::round((spec->min + 0.25 * (spec->max - spec->min)) / step) * step;
    ASSERT_NE(value, std::get<double>(spec->defaultValue));

    box->setValue(value);
    ASSERT_EQ(spy.count(), 1);
    EXPECT_NEAR(emitted(spy).getDouble(spec->key), value, 1e-9);
    EXPECT_NEAR(panel.parameters().getDouble(spec->key), value, 1e-9);

    const fs::path file = scratchFile("roundtrip.json");
    QString error;
    ASSERT_TRUE(panel.saveFile(QString::fromStdString(file.string()), &error))
        << error.toStdString();
    ParameterPanel other;
    ASSERT_TRUE(other.loadFile(QString::fromStdString(file.string()), &error))
        << error.toStdString();
    EXPECT_TRUE(other.parameters() == panel.parameters());
    EXPECT_NEAR(qobject_cast<QDoubleSpinBox*>(other.editor(spec->key))->value(), value, 1e-9);
}

TEST(ParameterPanelTest, ShowsTheValuesOfASetItIsGiven) {
    const ParameterSpec* intSpec = firstOfType(ParameterType::Int);
    const ParameterSpec* boolSpec = firstOfType(ParameterType::Bool);
    ASSERT_NE(intSpec, nullptr);
    ASSERT_NE(boolSpec, nullptr);
    core::ParameterSet set;
    const int value = int(intSpec->max);
    set.set(intSpec->key, value);
    set.set(boolSpec->key, !std::get<bool>(boolSpec->defaultValue));

    ParameterPanel panel;
    QSignalSpy spy(&panel, &ParameterPanel::parametersChanged);
    panel.setParameters(set);
    EXPECT_EQ(spy.count(), 1);  // one signal for the whole set, not one per editor
    EXPECT_EQ(qobject_cast<QSpinBox*>(panel.editor(intSpec->key))->value(), value);
    EXPECT_EQ(qobject_cast<QCheckBox*>(panel.editor(boolSpec->key))->isChecked(),
              !std::get<bool>(boolSpec->defaultValue));
    panel.setParameters(set);
    EXPECT_EQ(spy.count(), 1);  // unchanged set: nothing to tell the worker
}

TEST(ParameterPanelTest, ACorruptFileChangesNothingAndSaysWhy) {
    const ParameterSpec* spec = firstOfType(ParameterType::Int);
    ASSERT_NE(spec, nullptr);
    ParameterPanel panel;
    qobject_cast<QSpinBox*>(panel.editor(spec->key))->setValue(int(spec->max));
    const core::ParameterSet before = panel.parameters();

    const fs::path file = scratchFile("corrupt.json");
    std::ofstream(file) << "{\"schema\": 1, \"parameters\": {";
    QSignalSpy log(&panel, &ParameterPanel::logMessage);
    QString error;
    EXPECT_FALSE(panel.loadFile(QString::fromStdString(file.string()), &error));
    EXPECT_TRUE(error.contains("corrupt.json")) << error.toStdString();
    EXPECT_TRUE(panel.parameters() == before);
    EXPECT_EQ(qobject_cast<QSpinBox*>(panel.editor(spec->key))->value(), int(spec->max));
    ASSERT_EQ(log.count(), 1);
    EXPECT_EQ(log.last().at(0).value<core::MessageLevel>(), core::MessageLevel::Error);

    EXPECT_FALSE(panel.loadFile("/nonexistent/params.json", &error));
    EXPECT_TRUE(error.contains("/nonexistent/params.json")) << error.toStdString();
}

TEST(ParameterPanelTest, DecimalsFitTheRange) {
    ParameterSpec spec;
    spec.type = ParameterType::Double;
    spec.min = 0.001;
    spec.max = 1.0;
    spec.defaultValue = 0.02;
    EXPECT_EQ(ParameterPanel::decimalsFor(spec), 3);
    spec.min = 1.0;
    spec.max = 120.0;
    spec.defaultValue = 30.0;
    EXPECT_EQ(ParameterPanel::decimalsFor(spec), 1);
    spec.min = 0.0;
    spec.max = 20.0;
    spec.defaultValue = 0.93;
    EXPECT_EQ(ParameterPanel::decimalsFor(spec), 2);
}

}  // namespace
}  // namespace lasergrasp::ui
