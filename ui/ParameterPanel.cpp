#include "ui/ParameterPanel.h"

#include <algorithm>
#include <cmath>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QPushButton>
#include <QScrollArea>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QVBoxLayout>

namespace lasergrasp::ui {

namespace {

using core::ParameterSpec;
using core::ParameterType;

/// "sim.noise.sigma_z0_mm" -> "sim.noise": rows sharing a prefix share a group box.
std::string groupOf(const std::string& key) {
    const auto dot = key.rfind('.');
    return dot == std::string::npos ? std::string("general") : key.substr(0, dot);
}

/// "sim.noise.sigma_z0_mm" -> "sigma z0 mm".
QString labelOf(const std::string& key) {
    const auto dot = key.rfind('.');
    QString name = QString::fromStdString(dot == std::string::npos ? key : key.substr(dot + 1));
    return name.replace('_', ' ');
}

QString tooltipOf(const ParameterSpec& spec) {
    QString tip = QStringLiteral("<b>%1</b><br>%2")
                      .arg(QString::fromStdString(spec.key).toHtmlEscaped(),
                           QString::fromStdString(spec.doc).toHtmlEscaped());
    if (spec.type == ParameterType::Int || spec.type == ParameterType::Double) {
        tip += QStringLiteral("<br>Range %1 to %2 %3")
                   .arg(spec.min)
                   .arg(spec.max)
                   .arg(QString::fromStdString(spec.unit).toHtmlEscaped());
    }
    tip += QStringLiteral("<br>Default %1")
               .arg(QString::fromStdString(core::toString(spec.defaultValue)).toHtmlEscaped());
    return tip;
}

QString suffixOf(const ParameterSpec& spec) {
    return spec.unit.empty() ? QString() : " " + QString::fromStdString(spec.unit);
}

/// Fewest decimals that write v exactly (up to 6).
int decimalsOf(double v) {
    for (int d = 0; d < 6; ++d) {
        const double scaled = v * std::pow(10.0, d);
        if (std::abs(scaled - std::round(scaled)) < 1e-6) return d;
    }
    return 6;
}

double numberOf(const core::ParameterValue& value) {
    return std::holds_alternative<int>(value) ? std::get<int>(value) : std::get<double>(value);
}

}  // namespace

ParameterPanel::ParameterPanel(QWidget* parent) : QWidget(parent) {
    const auto& table = core::parameterTable();
    auto* content = new QWidget;
    auto* contentLayout = new QVBoxLayout(content);
    std::vector<std::pair<std::string, QFormLayout*>> groups;  // in table order
    editors_.resize(table.size(), nullptr);
    for (std::size_t row = 0; row < table.size(); ++row) {
        const std::string group = groupOf(table[row].key);
        auto it = std::find_if(groups.begin(), groups.end(),
                               [&](const auto& g) { return g.first == group; });
        if (it == groups.end()) {
            auto* box = new QGroupBox(QString::fromStdString(group), content);
            auto* form = new QFormLayout(box);
            form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
            contentLayout->addWidget(box);
            groups.emplace_back(group, form);
            it = std::prev(groups.end());
        }
        auto* label = new QLabel(labelOf(table[row].key));
        label->setToolTip(tooltipOf(table[row]));
        it->second->addRow(label, makeEditor(row));
    }
    contentLayout->addStretch(1);

    auto* scroll = new QScrollArea(this);
    scroll->setWidget(content);
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);

    auto* load = new QPushButton(tr("Load..."), this);
    auto* save = new QPushButton(tr("Save..."), this);
    auto* defaults = new QPushButton(tr("Defaults"), this);
    load->setToolTip(tr("Load parameters from a JSON file"));
    save->setToolTip(tr("Save the parameters to a JSON file"));
    defaults->setToolTip(tr("Reset every parameter to its default"));
    connect(load, &QPushButton::clicked, this, &ParameterPanel::onLoad);
    connect(save, &QPushButton::clicked, this, &ParameterPanel::onSave);
    connect(defaults, &QPushButton::clicked, this, &ParameterPanel::onDefaults);
    auto* buttons = new QHBoxLayout;
    buttons->addWidget(load);
    buttons->addWidget(save);
    buttons->addStretch(1);
    buttons->addWidget(defaults);

    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(scroll, 1);
    layout->addLayout(buttons);

    for (std::size_t row = 0; row < table.size(); ++row) showValue(row);
}

int ParameterPanel::decimalsFor(const ParameterSpec& spec) {
    const double span = spec.max - spec.min;
    // Two significant digits below the span's magnitude: 0..20 -> 1 decimal, 0.001..1 -> 3.
    int decimals = span > 0 ? 2 - int(std::floor(std::log10(span))) : 2;
    decimals = std::max({decimals, decimalsOf(spec.min), decimalsOf(spec.max),
                         decimalsOf(numberOf(spec.defaultValue))});
    return std::clamp(decimals, 1, 6);
}

QWidget* ParameterPanel::makeEditor(std::size_t row) {
    const ParameterSpec& spec = core::parameterTable()[row];
    QWidget* editor = nullptr;
    switch (spec.type) {
        case ParameterType::Bool: {
            auto* box = new QCheckBox;
            connect(box, &QCheckBox::toggled, this, [this, row](bool on) { userChanged(row, on); });
            editor = box;
            break;
        }
        case ParameterType::Int:
            editor = spinBox(row, new QSpinBox);
            break;
        case ParameterType::Double: {
            auto* box = new QDoubleSpinBox;
            const int decimals = decimalsFor(spec);
            box->setDecimals(decimals);  // first: setRange() rounds to the current decimals
            // A step of a hundredth of the range's magnitude, but no finer than the decimals show.
            const double span = spec.max - spec.min;
            const double magnitude = span > 0 ? std::pow(10.0, std::floor(std::log10(span))) : 1.0;
            box->setSingleStep(std::max(std::pow(10.0, -decimals), magnitude / 100.0));
            editor = spinBox(row, box);
            break;
        }
        case ParameterType::Choice: {
            auto* box = new QComboBox;
            for (const auto& choice : spec.choices) box->addItem(QString::fromStdString(choice));
            connect(box, &QComboBox::currentTextChanged, this,
                    [this, row](const QString& v) { userChanged(row, v.toStdString()); });
            editor = box;
            break;
        }
        case ParameterType::Text: {
            auto* line = new QLineEdit;
            // Committed when the user is done (Enter or focus out), not per keystroke.
            connect(line, &QLineEdit::editingFinished, this,
                    [this, row, line] { userChanged(row, line->text().toStdString()); });
            editor = line;
            break;
        }
    }
    editor->setObjectName(QString::fromStdString(spec.key));
    editor->setToolTip(tooltipOf(spec));
    editors_[row] = editor;
    return editor;
}

template <typename Box>
Box* ParameterPanel::spinBox(std::size_t row, Box* box) {
    using Value = decltype(box->value());
    const ParameterSpec& spec = core::parameterTable()[row];
    box->setRange(Value(spec.min), Value(spec.max));
    box->setSuffix(suffixOf(spec));
    box->setKeyboardTracking(false);  // one change per edit, not per keystroke
    connect(box, qOverload<Value>(&Box::valueChanged), this,
            [this, row](Value v) { userChanged(row, v); });
    return box;
}

void ParameterPanel::showValue(std::size_t row) {
    const ParameterSpec& spec = core::parameterTable()[row];
    QWidget* editor = editors_[row];
    const QSignalBlocker block(editor);  // showing a value is not a user change
    const core::ParameterValue& value = values_.get(spec.key);
    switch (spec.type) {
        case ParameterType::Bool:
            static_cast<QCheckBox*>(editor)->setChecked(std::get<bool>(value));
            break;
        case ParameterType::Int:
            static_cast<QSpinBox*>(editor)->setValue(std::get<int>(value));
            break;
        case ParameterType::Double:
            static_cast<QDoubleSpinBox*>(editor)->setValue(numberOf(value));
            break;
        case ParameterType::Choice:
            static_cast<QComboBox*>(editor)->setCurrentText(
                QString::fromStdString(std::get<std::string>(value)));
            break;
        case ParameterType::Text:
            static_cast<QLineEdit*>(editor)->setText(
                QString::fromStdString(std::get<std::string>(value)));
            break;
    }
}

void ParameterPanel::userChanged(std::size_t row, const core::ParameterValue& value) {
    const std::string& key = core::parameterTable()[row].key;
    if (values_.get(key) == value) return;  // e.g. focus left a text field without an edit
    try {
        values_.set(key, value);
    } catch (const core::ParameterError& e) {
        // Editors are range-limited, so this means the table and the editor disagree.
        emit logMessage(core::MessageLevel::Warning, QString::fromStdString(e.what()));
        showValue(row);
        return;
    }
    emit parametersChanged(values_);
}

void ParameterPanel::setParameters(const core::ParameterSet& params) {
    if (params == values_) return;
    values_ = params;
    for (std::size_t row = 0; row < editors_.size(); ++row) showValue(row);
    emit parametersChanged(values_);
}

QWidget* ParameterPanel::editor(const std::string& key) const {
    const auto& table = core::parameterTable();
    for (std::size_t row = 0; row < table.size(); ++row) {
        if (table[row].key == key) return editors_[row];
    }
    return nullptr;
}

bool ParameterPanel::loadFile(const QString& path, QString* error) {
    try {
        setParameters(core::ParameterSet::load(path.toStdString()));
    } catch (const std::exception& e) {
        if (error) *error = QString::fromStdString(e.what());
        emit logMessage(core::MessageLevel::Error,
                        tr("Parameters not loaded (current values kept): %1").arg(e.what()));
        return false;
    }
    emit logMessage(core::MessageLevel::Info, tr("Parameters loaded from %1").arg(path));
    return true;
}

bool ParameterPanel::saveFile(const QString& path, QString* error) {
    try {
        values_.save(path.toStdString());
    } catch (const std::exception& e) {
        if (error) *error = QString::fromStdString(e.what());
        emit logMessage(core::MessageLevel::Error, tr("Parameters not saved: %1").arg(e.what()));
        return false;
    }
    emit logMessage(core::MessageLevel::Info, tr("Parameters saved to %1").arg(path));
    return true;
}

void ParameterPanel::onLoad() {
    const QString path = QFileDialog::getOpenFileName(this, tr("Load parameters"), QString(),
                                                      tr("Parameter files (*.json)"));
    QString error;
    if (!path.isEmpty() && !loadFile(path, &error)) {
        QMessageBox::warning(this, tr("Parameters not loaded"),
                             tr("%1\n\nThe current values are kept.").arg(error));
    }
}

void ParameterPanel::onSave() {
    const QString path = QFileDialog::getSaveFileName(this, tr("Save parameters"), QString(),
                                                      tr("Parameter files (*.json)"));
    QString error;
    if (!path.isEmpty() && !saveFile(path, &error)) {
        QMessageBox::warning(this, tr("Parameters not saved"), error);
    }
}

void ParameterPanel::onDefaults() {
    setParameters(core::ParameterSet());
    emit logMessage(core::MessageLevel::Info, tr("Parameters reset to their defaults"));
}

}  // namespace lasergrasp::ui
