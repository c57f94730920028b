#include "EmbedDialog.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QFileInfo>
#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

#include <limits>

namespace mvr::studio {

EmbedDialog::EmbedDialog(const QString& program, const QString& volume, const QString& mask, QWidget* parent)
    : QDialog(parent), program_(program), volume_(volume), mask_(mask) {
    setWindowTitle(tr("Compute an embedding with mvr-embed"));
    runner_ = new EmbedRunner(this);
    auto* top = new QVBoxLayout(this);
    auto* intro = new QLabel(tr("%1 has no embedding yet. mvr-embed embeds its voxels in 2-D and writes the "
                                "embedding and a scene with a default transfer function, which then opens.")
                                 .arg(QFileInfo(volume).fileName()),
                             this);
    intro->setWordWrap(true);
    top->addWidget(intro);
    auto* form = new QFormLayout;
    top->addLayout(form);
    form->addRow(tr("Volume"), new QLabel(volume, this));
    if (!mask.isEmpty()) form->addRow(tr("Mask"), new QLabel(mask, this));
    method_ = new QComboBox(this);
    method_->addItem(tr("t-SNE (openTSNE)"), QStringLiteral("tsne"));
    method_->addItem(tr("UMAP"), QStringLiteral("umap"));
    form->addRow(tr("Method"), method_);
    maxPoints_ = new QSpinBox(this);
    maxPoints_->setRange(10, std::numeric_limits<int>::max());
    maxPoints_->setSingleStep(1000);
    maxPoints_->setToolTip(tr("mvr-embed --max-points: fit at most this many unique voxels, place the rest"));
    form->addRow(tr("Subsample size"), maxPoints_);
    seed_ = new QSpinBox(this);
    seed_->setRange(0, std::numeric_limits<int>::max());
    form->addRow(tr("Seed"), seed_);
    output_ = new QLineEdit(this);
    output_->setMinimumWidth(360);
    form->addRow(tr("Output folder"), output_);
    form->addRow(tr("Program"), new QLabel(program, this));
    bar_ = new QProgressBar(this);
    bar_->setRange(0, 100);
    bar_->setValue(0);
    top->addWidget(bar_);
    stage_ = new QLabel(tr("Not started"), this);
    stage_->setWordWrap(true);
    top->addWidget(stage_);
    errors_ = new QPlainTextEdit(this);
    errors_->setReadOnly(true);
    errors_->setMinimumHeight(120);
    errors_->hide();
    top->addWidget(errors_);
    auto* buttons = new QDialogButtonBox(this);
    compute_ = buttons->addButton(tr("Compute"), QDialogButtonBox::AcceptRole);
    cancel_ = buttons->addButton(QDialogButtonBox::Cancel);
    top->addWidget(buttons);

    setOptions(EmbedOptions{});
    connect(method_, &QComboBox::currentIndexChanged, this, [this] { refreshDefaultOutput(); });
    connect(seed_, &QSpinBox::valueChanged, this, [this] { refreshDefaultOutput(); });
    connect(output_, &QLineEdit::textEdited, this, [this] { outputEdited_ = true; });
    connect(compute_, &QPushButton::clicked, this, [this] { start(); });
    connect(cancel_, &QPushButton::clicked, this, [this] {
        if (runner_->isRunning())
            cancelRun();
        else
            QDialog::reject();
    });
    connect(runner_, &EmbedRunner::progressChanged, this, &EmbedDialog::onProgress);
    connect(runner_, &EmbedRunner::finished, this, &EmbedDialog::onFinished);
}

EmbedOptions EmbedDialog::options() const {
    EmbedOptions o;
    o.method = method_->currentData().toString();
    o.maxPoints = maxPoints_->value();
    o.seed = seed_->value();
    return o;
}

void EmbedDialog::setOptions(const EmbedOptions& o) {
    const int i = method_->findData(o.method);
    if (i >= 0) method_->setCurrentIndex(i);
    maxPoints_->setValue(o.maxPoints);
    seed_->setValue(o.seed);
    refreshDefaultOutput();
}

QString EmbedDialog::outputFolder() const { return output_->text().trimmed(); }

void EmbedDialog::setOutputFolder(const QString& dir) {
    output_->setText(dir);
    outputEdited_ = true;
}

void EmbedDialog::refreshDefaultOutput() {
    if (!outputEdited_) output_->setText(EmbedRunner::defaultOutputFolder(volume_, options()));
}

bool EmbedDialog::start() {
    errors_->hide();
    if (!runner_->start(program_, volume_, mask_, outputFolder(), options())) {
        showError(runner_->errorText());
        return false;
    }
    setRunning(true);
    return true;
}

void EmbedDialog::cancelRun() {
    runner_->cancel();
    stage_->setText(tr("Cancelling…"));
}

void EmbedDialog::reject() {
    if (runner_->isRunning()) {
        closeWhenCancelled_ = true; // closes when the process has ended (onFinished)
        cancelRun();
        return;
    }
    QDialog::reject();
}

void EmbedDialog::setRunning(bool on) {
    compute_->setEnabled(!on);
    for (QWidget* w : std::initializer_list<QWidget*>{method_, maxPoints_, seed_, output_}) w->setEnabled(!on);
    cancel_->setText(on ? tr("Cancel run") : tr("Close"));
}

void EmbedDialog::onProgress(int done, int total, const QString& stage) {
    if (total > 0) {
        bar_->setRange(0, total);
        bar_->setValue(done);
    } else {
        bar_->setRange(0, 0); // busy until mvr-embed's first line
    }
    stage_->setText(stage);
}

void EmbedDialog::showError(const QString& message) {
    errors_->setPlainText(message);
    errors_->show();
    stage_->setText(message.section(QLatin1Char('\n'), 0, 0));
    emit failed(message);
}

void EmbedDialog::onFinished(EmbedRunner::Outcome outcome) {
    setRunning(false);
    switch (outcome) {
    case EmbedRunner::Outcome::Succeeded:
        bar_->setRange(0, 100);
        bar_->setValue(100);
        stage_->setText(tr("Done: %1").arg(runner_->scenePath()));
        emit sceneReady(runner_->scenePath());
        accept();
        break;
    case EmbedRunner::Outcome::Cancelled:
        bar_->setRange(0, 100);
        bar_->setValue(0);
        stage_->setText(tr("Cancelled; nothing was written."));
        if (closeWhenCancelled_) QDialog::reject();
        break;
    case EmbedRunner::Outcome::Failed:
        bar_->setRange(0, 100);
        showError(runner_->errorText());
        break;
    }
}

} // namespace mvr::studio
