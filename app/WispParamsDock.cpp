#include "WispParamsDock.h"

#include <QFormLayout>
#include <QLabel>
#include <QScrollArea>
#include <QVBoxLayout>

#include "DistributionParamsForm.h"
#include "SeedEdit.h"
#include "StyleSession.h"
#include "VerticalScrollArea.h"

WispParamsDock::WispParamsDock(StyleSession* session, QWidget* parent)
    : QDockWidget(tr("Wisp Parameters"), parent), session_(session)
{
    setObjectName(QStringLiteral("WispParamsDock"));
    auto* body = new QWidget(this);
    auto* layout = new QVBoxLayout(body);
    title_ = new QLabel(body);
    title_->setObjectName(QStringLiteral("wispName"));
    layout->addWidget(title_);
    form_ = new DistributionParamsForm(body);
    layout->addWidget(form_);
    seed_ = new SeedEdit(form_);
    seed_->setObjectName(QStringLiteral("seed"));
    seed_->setToolTip(tr("The wisp's own random seed: another value gives other strands"));
    strandCount_ = new QLabel(form_);
    strandCount_->setObjectName(QStringLiteral("strandCount"));
    achievedDensity_ = new QLabel(form_);
    achievedDensity_->setObjectName(QStringLiteral("achievedDensity"));
    form_->formLayout()->addRow(tr("Seed"), seed_);
    form_->formLayout()->addRow(tr("Strands"), strandCount_);
    form_->formLayout()->addRow(tr("Achieved density"), achievedDensity_);
    layout->addStretch(1);
    // The shape operators make the form taller than a small screen: it scrolls.
    auto* scroll = verticalScrollArea(this, body);
    scroll->setObjectName(QStringLiteral("wispParamsScroll"));
    setWidget(scroll);

    connect(form_, &DistributionParamsForm::paramsEdited, this,
            [this](const hair::DistributionParams& p) {
                if (wisp_ && !session_->setParams(*wisp_, p))
                    refresh_();
            });
    connect(seed_, &SeedEdit::seedEdited, this, [this](std::uint64_t seed) {
        if (wisp_ && !session_->setWispSeed(*wisp_, seed))
            refresh_();
    });
    connect(session_, &StyleSession::documentReset, this, &WispParamsDock::clearWisp);
    connect(session_, &StyleSession::wispRemoved, this, [this](std::uint32_t id) {
        if (wisp_ == id)
            clearWisp();
    });
    connect(session_, &StyleSession::wispChanged, this, [this](std::uint32_t id) {
        if (wisp_ == id)
            refresh_();
    });
    connect(session_, &StyleSession::strandsChanged, this, [this](std::uint32_t id) {
        if (wisp_ == id)
            refreshCounts_();
    });
    clearWisp();
}

void WispParamsDock::setWisp(std::uint32_t id)
{
    if (!session_->hasHead() || !session_->wisp(id))
    {
        clearWisp();
        return;
    }
    wisp_ = id;
    refresh_();
}

void WispParamsDock::clearWisp()
{
    wisp_.reset();
    refresh_();
}

void WispParamsDock::refresh_()
{
    const hair::Wisp* w = wisp_ ? session_->wisp(*wisp_) : nullptr;
    widget()->setEnabled(w != nullptr);
    if (!w)
    {
        title_->setText(tr("No wisp selected"));
        strandCount_->clear();
        achievedDensity_->clear();
        return;
    }
    title_->setText(QString::fromStdString(w->name));
    form_->setParams(w->params);
    seed_->setSeed(w->seed);
    refreshCounts_();
}

void WispParamsDock::refreshCounts_()
{
    if (!wisp_ || !session_->wisp(*wisp_))
        return;
    strandCount_->setText(QString::number(session_->strands(*wisp_).strand_count()));
    achievedDensity_->setText(
        tr("%1 strands/cm²").arg(session_->achievedDensity(*wisp_), 0, 'f', 1));
}
