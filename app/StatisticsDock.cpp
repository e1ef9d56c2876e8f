#include "StatisticsDock.h"

#include <chrono>
#include <algorithm>
#include <cmath>

#include <QBoxLayout>
#include <QComboBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QGridLayout>
#include <QLabel>
#include <QMainWindow>
#include <QPushButton>
#include <QScrollArea>
#include <QStringList>
#include <QTabWidget>

#include <vtkAxis.h>
#include <vtkCharArray.h>
#include <vtkChartXY.h>
#include <vtkDoubleArray.h>
#include <vtkPen.h>
#include <vtkPlotArea.h>
#include <vtkPlotBar.h>
#include <vtkPlotLine.h>
#include <vtkPlotPoints.h>
#include <vtkTable.h>

#include "SavePath.h"
#include "ComparisonPanel.h"
#include "FigureLabels.h"
#include "ReferenceHair.h"
#include "StatisticsChart.h"
#include "StyleSession.h"
#include "VerticalScrollArea.h"

StatisticsDock::StatisticsDock(StatisticsModel* model, QWidget* parent)
    : QDockWidget(tr("Statistics"), parent), model_(model)
{
    setObjectName(QStringLiteral("StatisticsDock"));
    tabs_ = new QTabWidget(this);
    tabs_->setObjectName(QStringLiteral("statisticsTabs"));
    tabs_->setDocumentMode(true);
    auto* body = new QWidget(tabs_);
    layout_ = new QBoxLayout(QBoxLayout::LeftToRight, body);

    // The scope switch, the numbers (scrolling when the dock is short) and the export buttons.
    auto* side = new QWidget(body);
    auto* sideLayout = new QVBoxLayout(side);
    sideLayout->setContentsMargins(0, 0, 0, 0);
    scopeBox_ = new QComboBox(side);
    scopeBox_->setObjectName(QStringLiteral("scope"));
    scopeBox_->addItem(tr("Selected wisp"));
    scopeBox_->addItem(tr("Whole style"));
    scopeBox_->addItem(tr("Reference hair"));
    scopeBox_->setToolTip(tr("Show the figures of the selected wisp, of every wisp together, or "
                             "of the reference hair (File > Import Reference Hair...)"));
    sideLayout->addWidget(scopeBox_);
    auto* scroll = verticalScrollArea(side);
    auto* numbers = new QWidget(scroll);
    auto* numbersLayout = new QVBoxLayout(numbers);
    numbersLayout->setContentsMargins(0, 0, 0, 0);
    title_ = valueLabel(numbers, "scopeTitle");
    title_->setWordWrap(true);
    numbersLayout->addWidget(title_);
    // A grid, not a QFormLayout: inside the scroll area a form gave a wrapped figure one line of
    // height however many it wrapped to (its other lines were cut); a grid row takes the height
    // the figure needs at its width.
    auto* form = new QGridLayout;
    form->setVerticalSpacing(3);
    form->setColumnStretch(1, 1);
    strandCount_ = valueLabel(numbers, "strandCount");
    area_ = valueLabel(numbers, "area");
    requestedDensity_ = valueLabel(numbers, "requestedDensity");
    achievedDensity_ = valueLabel(numbers, "achievedDensity");
    keyLength_ = valueLabel(numbers, "keyLength");
    lengthFit_ = valueLabel(numbers, "lengthFit");
    offsetFit_ = valueLabel(numbers, "offsetFit");
    shapeFigures_ = valueLabel(numbers, "shapeFigures");
    shapeFigures_->setWordWrap(true);
    headFigures_ = valueLabel(numbers, "headFigures");
    headFigures_->setWordWrap(true);
    headFigures_->setToolTip(
        tr("Keeping hair out of the head (Style settings): member points the generator moved out "
           "to the margin and the largest move; for the style, also the member points found "
           "inside the head, measured exactly"));
    const std::pair<QLabel*, QString> figures[] = {{strandCount_, tr("Strands")},
                                                   {area_, tr("Area")},
                                                   {requestedDensity_, tr("Requested density")},
                                                   {achievedDensity_, tr("Achieved density")},
                                                   {keyLength_, tr("Key strand length")},
                                                   {lengthFit_, tr("Length fit")},
                                                   {offsetFit_, tr("Offset growth")},
                                                   {shapeFigures_, tr("Shape")},
                                                   {headFigures_, tr("Head")}};
    for (const auto& [field, title] : figures)
    {
        auto* label = new QLabel(title, numbers);
        const int row = form->rowCount();
        form->addWidget(label, row, 0, Qt::AlignLeft | Qt::AlignTop);
        form->addWidget(field, row, 1);
        rowTitles_.insert(field, label);
    }
    numbersLayout->addLayout(form);
    numbersLayout->addStretch(1);
    scroll->setWidget(numbers);
    sideLayout->addWidget(scroll, 1);
    // Two rows of buttons: one row of three would make the side panel, and with it the dock and
    // the window, wider than a 1280-pixel screen has room for.
    auto* buttons = new QGridLayout;
    buttons->setSpacing(4);
    exportCsv_ = new QPushButton(tr("Export CSV..."), side);
    exportCsv_->setObjectName(QStringLiteral("exportCsv"));
    exportCsv_->setToolTip(tr("Export every figure of the scope shown as a CSV table (the one "
                              "hairgen stats writes)"));
    exportLength_ = new QPushButton(tr("Histogram PNG..."), side);
    exportLength_->setObjectName(QStringLiteral("exportLengthPng"));
    exportLength_->setToolTip(tr("Save the length histogram as a PNG image"));
    exportOffsets_ = new QPushButton(tr("Offsets PNG..."), side);
    exportOffsets_->setObjectName(QStringLiteral("exportOffsetsPng"));
    exportOffsets_->setToolTip(tr("Save the offset plot as a PNG image"));
    buttons->addWidget(exportCsv_, 0, 0, 1, 2);
    buttons->addWidget(exportLength_, 1, 0);
    buttons->addWidget(exportOffsets_, 1, 1);
    sideLayout->addLayout(buttons);
    status_ = valueLabel(side, "statisticsStatus");
    status_->setWordWrap(true);
    status_->setStyleSheet(QStringLiteral("color: gray"));
    sideLayout->addWidget(status_);
    // As wide as its figures want up to 350 pixels, and down to 230 when the window is narrow:
    // with the two charts (StatisticsChart's minimum) the dock fits between the side docks on a
    // 1280-pixel screen.
    side->setMinimumWidth(230);
    side->setMaximumWidth(350);
    layout_->addWidget(side, 0);

    lengthChart_ = new StatisticsChart(body);
    lengthChart_->setObjectName(QStringLiteral("lengthChart"));
    offsetChart_ = new StatisticsChart(body);
    offsetChart_->setObjectName(QStringLiteral("offsetChart"));
    lengthChart_->setLegendCorner(Qt::TopLeftCorner);
    lengthChart_->setToolTip(
        tr("Bars: the generated member lengths per bin. Red: the counts the "
           "requested truncated Gaussian expects per bin (mean 0.95 K, sd = "
           "length variation x K, cut to [0.90 K, 1.00 K]; K = key strand length)."));
    // At the top, above the plots (StatisticsChart keeps room for it): at the bottom right it
    // covered the band of the first control points.
    offsetChart_->setLegendCorner(Qt::TopRightCorner);
    offsetChart_->setToolTip(
        tr("Blue: the offset the generator adds to a member at each control point "
           "(its root shift taken out), mean and +-1 sd: it grows by the offset "
           "growth per control point. Grey dashed: the distance of the member's "
           "point from the key strand's, mean."));
    layout_->addWidget(lengthChart_, 1);
    layout_->addWidget(offsetChart_, 1);
    tabs_->addTab(body, tr("Statistics"));
    comparison_ = new ComparisonPanel(tabs_);
    comparison_->setReference(model_->reference());
    tabs_->addTab(comparison_, tr("Comparison"));
    setWidget(tabs_);

    // The plots; their tables are replaced on each refresh.
    vtkChartXY* lc = lengthChart_->chart();
    lc->SetBarWidthFraction(0.9f);
    lengthBars_ = vtkPlotBar::SafeDownCast(lc->AddPlot(vtkChart::BAR));
    lengthBars_->SetColor(110, 150, 200, 255);
    lengthBars_->SetLabel("generated");
    expectedCurve_ = lc->AddPlot(vtkChart::LINE);
    expectedCurve_->SetColor(200, 40, 40, 255);
    expectedCurve_->SetWidth(2.0f);
    expectedCurve_->SetLabel("expected");
    if (auto* points = vtkPlotPoints::SafeDownCast(expectedCurve_))
    {
        points->SetMarkerStyle(vtkPlotPoints::CIRCLE);
        points->SetMarkerSize(6.0f);
    }

    vtkChartXY* oc = offsetChart_->chart();
    offsetBand_ = vtkPlotArea::SafeDownCast(oc->AddPlot(vtkChart::AREA));
    offsetBand_->SetColor(0.55, 0.75, 0.95);
    offsetBand_->SetLabel("offset \xC2\xB1 1 sd");
    offsetBand_->SetValidPointMaskName("valid");
    offsetMean_ = oc->AddPlot(vtkChart::LINE);
    offsetMean_->SetColor(20, 80, 170, 255);
    offsetMean_->SetWidth(2.0f);
    offsetMean_->SetLabel("offset, mean");
    keyDistanceMean_ = oc->AddPlot(vtkChart::LINE);
    keyDistanceMean_->SetColor(90, 90, 90, 255);
    keyDistanceMean_->SetWidth(1.5f);
    keyDistanceMean_->GetPen()->SetLineType(vtkPen::DASH_LINE);
    keyDistanceMean_->SetLabel("distance from key, mean");
    for (vtkPlot* p : {offsetMean_, keyDistanceMean_})
        if (auto* points = vtkPlotPoints::SafeDownCast(p))
        {
            points->SetMarkerStyle(vtkPlotPoints::CIRCLE);
            points->SetMarkerSize(5.0f);
            points->SetValidPointMaskName("valid");
        }
    offsetChart_->chart()->GetAxis(vtkAxis::BOTTOM)->SetTitle("control point index");

    connect(scopeBox_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this](int i) {
        setScope(i == 0 ? Scope::Wisp : i == 1 ? Scope::Style : Scope::Reference);
    });
    connect(model_, &StatisticsModel::referenceStatisticsChanged, this, [this] {
        comparison_->setReference(model_->reference());
        if (scope_ == Scope::Reference && shown_)
            refresh();
    });
    connect(comparison_, &ComparisonPanel::errorOccurred, this, &StatisticsDock::errorOccurred);
    connect(comparison_, &ComparisonPanel::exported, this, &StatisticsDock::exported);
    connect(exportCsv_, &QPushButton::clicked, this, &StatisticsDock::chooseAndExportCsv);
    connect(exportLength_, &QPushButton::clicked, this,
            [this] { chooseAndExportPlot(Plot::LengthHistogram); });
    connect(exportOffsets_, &QPushButton::clicked, this,
            [this] { chooseAndExportPlot(Plot::Offsets); });
    connect(model_, &StatisticsModel::wispStatisticsChanged, this, [this] {
        if (scope_ == Scope::Wisp)
            refresh();
    });
    connect(model_, &StatisticsModel::styleStatisticsChanged, this, [this] {
        if (scope_ == Scope::Style)
            refresh();
    });
    // Computed only while visible; laid out in a row at the top or bottom, in a column at a side.
    connect(this, &QDockWidget::visibilityChanged, this, [this](bool visible) {
        shown_ = visible;
        updateDemand_();
        if (visible)
            refresh();
    });
    connect(this, &QDockWidget::dockLocationChanged, this, [this](Qt::DockWidgetArea area) {
        const bool atSide = area == Qt::LeftDockWidgetArea || area == Qt::RightDockWidgetArea;
        layout_->setDirection(atSide ? QBoxLayout::TopToBottom : QBoxLayout::LeftToRight);
    });
    refresh();
}

StatisticsDock::~StatisticsDock()
{
    if (model_)
    {
        model_->setWanted(this, Scope::Wisp, false);
        model_->setWanted(this, Scope::Style, false);
        model_->setWanted(this, Scope::Reference, false);
    }
}

void StatisticsDock::showTab(int index)
{
    tabs_->setCurrentIndex(index);
}

int StatisticsDock::currentTab() const
{
    return tabs_->currentIndex();
}

StatisticsChart* StatisticsDock::chart(Plot plot) const
{
    return plot == Plot::LengthHistogram ? lengthChart_ : offsetChart_;
}

void StatisticsDock::setScope(Scope scope)
{
    if (scope == scope_)
        return;
    scope_ = scope;
    {
        const QSignalBlocker block(scopeBox_);
        scopeBox_->setCurrentIndex(scope == Scope::Wisp ? 0 : scope == Scope::Style ? 1 : 2);
    }
    updateDemand_();
    refresh();
}

void StatisticsDock::updateDemand_()
{
    if (!model_)
        return;
    model_->setWanted(this, Scope::Wisp, shown_ && scope_ == Scope::Wisp);
    model_->setWanted(this, Scope::Style, shown_ && scope_ == Scope::Style);
    model_->setWanted(this, Scope::Reference, shown_ && scope_ == Scope::Reference);
}

QString StatisticsDock::lengthUnit_() const
{
    // Lengths are shown in cm on every head, as the parameters are set: libhair's bundles
    // (wisp_statistics, style_statistics, reference_statistics) report them in cm.
    return tr("cm");
}

void StatisticsDock::refresh()
{
    if (!model_)
        return;
    const auto t0 = std::chrono::steady_clock::now();
    std::shared_ptr<const hair::ReferenceStatistics> reference;
    setRowTitles_(scope_ == Scope::Reference);
    if (scope_ == Scope::Reference)
    {
        reference = model_->referenceStatistics();
        if (reference)
            showReference_(*reference);
        else
            showNothing_(model_->error(Scope::Reference).isEmpty()
                             ? tr("Computing...")
                             : model_->error(Scope::Reference));
    }
    else if (scope_ == Scope::Wisp)
    {
        if (const auto w = model_->wispStatistics())
            showWisp_(*w);
        else
            showNothing_(model_->wisp()
                             ? model_->error(Scope::Wisp)
                             : tr("Select a wisp (click its key strand or its triangles) "
                                  "to see its statistics."));
    }
    else
    {
        if (const auto s = model_->styleStatistics())
            showStyle_(*s);
        else
            showNothing_(model_->error(Scope::Style).isEmpty() ? tr("Computing...")
                                                               : model_->error(Scope::Style));
    }
    lengthChart_->render();
    offsetChart_->render();
    refreshMs_ =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const bool have = scope_ == Scope::Reference ? reference != nullptr
                      : scope_ == Scope::Wisp    ? model_->wispStatistics() != nullptr
                                                 : model_->styleStatistics() != nullptr;
    exportCsv_->setEnabled(have);
    exportLength_->setEnabled(have);
    exportOffsets_->setEnabled(have && scope_ != Scope::Reference);
    if (have)
    {
        const double computed = scope_ == Scope::Reference ? model_->reference()->statisticsMs()
                                : scope_ == Scope::Wisp
                                    ? model_->wispComputeMs()
                                    : model_->styleSnapshotMs() + model_->styleComputeMs();
        status_->setText(tr("Computed in %1 ms, drawn in %2 ms")
                             .arg(computed, 0, 'f', 1)
                             .arg(refreshMs_, 0, 'f', 1));
    }
}

void StatisticsDock::showNothing_(const QString& why)
{
    title_->setText(why);
    for (QLabel* l : {strandCount_, area_, requestedDensity_, achievedDensity_, keyLength_,
                      lengthFit_, offsetFit_, shapeFigures_, headFigures_})
        clearNumber(l);
    status_->clear();
    for (vtkPlot* p : {static_cast<vtkPlot*>(lengthBars_), expectedCurve_,
                       static_cast<vtkPlot*>(offsetBand_), offsetMean_, keyDistanceMean_})
        p->SetVisible(false);
}

void StatisticsDock::showWisp_(const hair::WispStatistics& w)
{
    const QString unit = lengthUnit_();
    title_->setText(tr("%1 (id %2)").arg(QString::fromStdString(w.name)).arg(w.wisp_id));
    area_->setToolTip(tr("The area of the wisp's scalp triangles"));
    requestedDensity_->setToolTip(tr("The wisp's density parameter"));
    const hair::DensityFigures& d = w.density;
    setNumber(strandCount_, static_cast<double>(d.strand_count),
              tr("%1 (expected %2)").arg(d.strand_count).arg(d.expected_strand_count, 0, 'f', 1));
    setNumber(area_, d.area_cm2, tr("%1 cm²").arg(d.area_cm2, 0, 'f', 3));
    setNumber(requestedDensity_, d.requested_density,
              tr("%1 strands/cm²").arg(fixedNumber(d.requested_density, 1)));
    setNumber(achievedDensity_, d.achieved_density,
              tr("%1 strands/cm²").arg(fixedNumber(d.achieved_density, 1)));
    const double keyCm = w.key_length;
    setNumber(keyLength_, keyCm, tr("%1 %2").arg(fixedNumber(keyCm, 2), unit));
    lengthBars_->SetLabel("generated");
    showHistogram_(w.length_histogram, w.length_fit, false);
    showOffsets_(w.offsets, w.offset_growth_fit, &w.params);
    showShape_(w.shape, &w.params.shape, w.params.shape.any_enabled());
    if (model_->session()->document().collision.enabled)
        setNumber(headFigures_, static_cast<double>(w.points_pushed),
                  tr("%n point(s) moved out of the head (largest move %1 cm)", nullptr,
                     static_cast<int>(w.points_pushed))
                      .arg(fixedNumber(w.max_push_cm, 3)));
    else
        setNumber(headFigures_, 0.0, tr("not kept out of the head (Style settings)"));
}

void StatisticsDock::showStyle_(const hair::StyleStatistics& s)
{
    const QString unit = lengthUnit_();
    const QString name = s.style_name.empty() ? model_->session()->displayName()
                                              : QString::fromStdString(s.style_name);
    title_->setText(tr("%1: %n wisp(s)", nullptr, static_cast<int>(s.wisps.size())).arg(name));
    const hair::DensityFigures& d = s.density;
    setNumber(strandCount_, static_cast<double>(d.strand_count),
              tr("%1 (expected %2)").arg(d.strand_count).arg(d.expected_strand_count, 0, 'f', 1));
    setNumber(area_, d.area_cm2, tr("%1 cm²").arg(d.area_cm2, 0, 'f', 2));
    area_->setToolTip(tr("The sum of the wisps' areas (a triangle in two wisps counts twice)"));
    setNumber(requestedDensity_, d.requested_density,
              tr("%1 strands/cm²").arg(fixedNumber(d.requested_density, 1)));
    requestedDensity_->setToolTip(tr("The wisps' densities, weighted by their areas"));
    setNumber(achievedDensity_, d.achieved_density,
              tr("%1 strands/cm²").arg(fixedNumber(d.achieved_density, 1)));
    const hair::SampleStatistics& k = s.key_length;
    setNumber(keyLength_, k.mean,
              tr("%1 %2 mean, sd %3 (%4 to %5)")
                  .arg(fixedNumber(k.mean, 2), unit, fixedNumber(k.sd, 2), fixedNumber(k.min, 2),
                       fixedNumber(k.max, 2)));
    lengthBars_->SetLabel("generated");
    showHistogram_(s.relative_length_histogram, s.relative_length_fit, true);
    showOffsets_(s.offsets, s.offset_growth_fit, nullptr);
    const bool any = std::any_of(s.wisps.begin(), s.wisps.end(), [](const hair::WispStatistics& w) {
        return w.params.shape.any_enabled();
    });
    showShape_(s.shape, nullptr, any);
    if (s.head_collision)
    {
        setNumber(headFigures_, static_cast<double>(s.head.points_inside),
                  tr("%1 of %2 member points inside; %3 moved out to %4 cm (largest move %5 cm)")
                      .arg(s.head.points_inside)
                      .arg(s.head.points_checked)
                      .arg(s.head.points_pushed)
                      .arg(fixedNumber(s.head_margin_cm, 3))
                      .arg(fixedNumber(s.head.max_push_cm, 3)));
        headFigures_->setProperty("points_pushed", static_cast<double>(s.head.points_pushed));
    }
    else
        setNumber(headFigures_, 0.0, tr("not kept out of the head (Style settings)"));
}

void StatisticsDock::showShape_(const hair::ShapeFigures& f, const hair::ShapeOperators* requested,
                                bool any)
{
    const QString unit = lengthUnit_();
    shapeFigures_->setProperty("value", f.residual_rms);
    shapeFigures_->setProperty("curl_radius", f.curl_radius);
    shapeFigures_->setProperty("curl_pitch", f.curl_pitch);
    shapeFigures_->setProperty("wave_amplitude", f.wave_amplitude);
    shapeFigures_->setProperty("frizz_amplitude", f.frizz_amplitude);
    shapeFigures_->setProperty("twist", f.twist);
    shapeFigures_->setProperty("clump_ratio", f.clump_ratio);
    shapeFigures_->setToolTip(
        tr("Measured from the members' points relative to the key strand in its frame "
           "(hair::ShapeFigures): each figure reads as its operator's parameter when that "
           "operator alone shapes the wisp"));
    if (!any)
    {
        shapeFigures_->setText(tr("no operator on (the paper's model); residual %1 %2")
                                   .arg(fixedNumber(f.residual_rms, 3), unit));
        return;
    }
    QStringList lines;
    const auto req = [&](bool on, double v, int decimals) {
        return requested && on ? tr(" (requested %1)").arg(fixedNumber(v, decimals)) : QString();
    };
    // The style pools different wisps: every figure is shown; a wisp shows its operators'.
    const hair::ShapeOperators none;
    const hair::ShapeOperators& r = requested ? *requested : none;
    if (!requested || r.curl.enabled)
        lines << tr("curl radius %1 %2%3, pitch %4 %2%5")
                     .arg(fixedNumber(f.curl_radius, 3), unit,
                          req(r.curl.enabled, r.curl.radius, 3), fixedNumber(f.curl_pitch, 2),
                          req(r.curl.enabled, r.curl.pitch, 2));
    if (!requested || r.wave.enabled)
        lines << tr("wave amplitude %1 %2%3")
                     .arg(fixedNumber(f.wave_amplitude, 3), unit,
                          req(r.wave.enabled, r.wave.amplitude, 3));
    if (!requested || r.twist.enabled)
        lines << tr("twist %1 turns/%2%3")
                     .arg(fixedNumber(f.twist, 3), unit,
                          req(r.twist.enabled, r.twist.turns_per_cm, 3));
    if (!requested || r.clump.enabled)
        lines << tr("clump ratio %1 (tips over halfway)").arg(fixedNumber(f.clump_ratio, 3));
    if (!requested || r.frizz.enabled)
        lines << tr("frizz %1 %2 at the tips%3")
                     .arg(fixedNumber(f.frizz_amplitude, 3), unit,
                          req(r.frizz.enabled, r.frizz.amplitude, 3));
    lines << tr("%1 members measured").arg(f.members);
    shapeFigures_->setText(lines.join(QLatin1Char('\n')));
}

void StatisticsDock::setRowTitles_(bool reference)
{
    const std::pair<QLabel*, QString> rows[] = {
        {area_, reference ? tr("Scalp area") : tr("Area")},
        {requestedDensity_, reference ? tr("Requested density") : tr("Requested density")},
        {achievedDensity_, reference ? tr("Roots on the scalp") : tr("Achieved density")},
        {keyLength_, reference ? tr("Strand length") : tr("Key strand length")},
        {lengthFit_, reference ? tr("Length fit") : tr("Length fit")},
        {offsetFit_, reference ? tr("Offsets") : tr("Offset growth")},
    };
    for (const auto& [field, title] : rows)
        if (QLabel* label = rowTitles_.value(field))
            label->setText(title);
}

void StatisticsDock::showReference_(const hair::ReferenceStatistics& r)
{
    // Reference hair has no style: no requested density, no key strands, no requested length
    // distribution, no members to offset. What applies: counts, lengths, roots on the scalp.
    const QString unit = lengthUnit_();
    const ReferenceHair* reference = model_->reference();
    title_->setText(tr("Reference hair: %1").arg(QFileInfo(reference->path()).fileName()));
    setNumber(strandCount_, static_cast<double>(r.strand_count),
              tr("%1 (%2 points)").arg(r.strand_count).arg(r.point_count));
    const hair::RootDensityMap& m = r.root_density;
    setNumber(area_, m.domain_area_cm2, tr("%1 cm²").arg(m.domain_area_cm2, 0, 'f', 2));
    area_->setToolTip(tr("The area of the head's scalp, over which the roots are counted"));
    setNoNumber(requestedDensity_, tr("does not apply (no style)"));
    requestedDensity_->setToolTip(tr("Reference hair was not generated from wisps with a density"));
    const double onScalp = static_cast<double>(m.roots - m.off_scalp_strands.size());
    const double density =
        m.domain_area_cm2 > 0.0 ? static_cast<double>(m.roots) / m.domain_area_cm2 : 0.0;
    achievedDensity_->setWordWrap(true);
    setNumber(achievedDensity_, density,
              tr("%1 strands/cm², %2 off the scalp")
                  .arg(fixedNumber(density, 1))
                  .arg(m.off_scalp_strands.size()));
    achievedDensity_->setProperty("on_scalp", onScalp);
    achievedDensity_->setProperty("max_root_distance", m.max_root_distance);
    achievedDensity_->setToolTip(tr("Each root counts on its nearest scalp triangle "
                                    "(hair::root_density_map): %1 roots within %2 cm of the scalp; "
                                    "the farthest is %3 %4 from it. Roots away from the scalp mean "
                                    "the reference is not aligned with the head.")
                                     .arg(onScalp)
                                     .arg(model_->options().off_scalp_tolerance_cm)
                                     .arg(fixedNumber(m.max_root_distance, 3), unit));
    const hair::SampleStatistics& l = r.length;
    setNumber(keyLength_, l.mean,
              tr("%1 %2 mean, sd %3\n(%4 to %5)")
                  .arg(fixedNumber(l.mean, 2), unit, fixedNumber(l.sd, 2), fixedNumber(l.min, 2),
                       fixedNumber(l.max, 2)));
    showHistogram_(r.length_histogram, hair::GoodnessOfFit{}, false);
    lengthChart_->setAxisTitles(tr("strand length (%1)").arg(unit), tr("strands per bin"));
    lengthBars_->SetLabel("reference");
    setNoNumber(lengthFit_, tr("does not apply (no requested\nlength distribution)"));
    setNoNumber(offsetFit_, tr("do not apply (no key strands)"));
    setNoNumber(shapeFigures_, tr("does not apply (no key strands)"));
    for (vtkPlot* p : {static_cast<vtkPlot*>(offsetBand_), offsetMean_, keyDistanceMean_})
        p->SetVisible(false);
}

void StatisticsDock::showHistogram_(const hair::Histogram& h, const hair::GoodnessOfFit& fit,
                                    bool relative)
{
    const int bins = h.bins();
    auto table = vtkSmartPointer<vtkTable>::New();
    auto centre = StatisticsChart::addColumn(table, "length", bins);
    auto lower = StatisticsChart::addColumn(table, "lower", bins);
    auto upper = StatisticsChart::addColumn(table, "upper", bins);
    auto count = StatisticsChart::addColumn(table, "count", bins);
    auto expected = StatisticsChart::addColumn(table, "expected", bins);
    // Relative lengths have no unit; lengths are in cm (the bundles').
    for (int i = 0; i < bins; ++i)
    {
        const auto k = static_cast<std::size_t>(i);
        lower->SetValue(i, h.bin_lower(i));
        upper->SetValue(i, h.bin_upper(i));
        centre->SetValue(i, 0.5 * (h.bin_lower(i) + h.bin_upper(i)));
        count->SetValue(i, static_cast<double>(h.counts[k]));
        expected->SetValue(i, h.expected.empty() ? std::nan("") : h.expected[k]);
    }
    lengthTable_ = table;
    lengthBars_->SetInputData(table, "length", "count");
    expectedCurve_->SetInputData(table, "length", "expected");
    lengthBars_->SetVisible(true);
    expectedCurve_->SetVisible(!h.expected.empty());
    lengthChart_->setAxisTitles(relative ? tr("relative member length L / K")
                                         : tr("member length (%1)").arg(lengthUnit_()),
                                tr("strands per bin"));
    lengthChart_->setBottomRange(h.lower, h.upper);
    lengthChart_->chart()->RecalculateBounds();

    lengthFit_->setProperty("chi_square", fit.chi_square);
    lengthFit_->setProperty("degrees_of_freedom", fit.degrees_of_freedom);
    lengthFit_->setProperty("p_value", fit.p_value);
    QString text;
    if (fit.degrees_of_freedom > 0)
    {
        text =
            tr("χ² %1, %2 df, p %3: %4")
                .arg(fit.chi_square, 0, 'f', 2)
                .arg(fit.degrees_of_freedom)
                .arg(pValueText(fit.p_value), fit.p_value < 0.001 ? tr("differs (p < 0.001)")
                                                                  : tr("consistent (p ≥ 0.001)"));
        lengthFit_->setToolTip(
            tr("Pearson's chi-square test of the histogram against the expected counts "
               "(bins merged until each expects 5). A p-value under 0.001 says the "
               "lengths do not follow the requested distribution."));
    }
    else
        text = tr("no test (too few strands, or no length variation)");
    if (h.below > 0 || h.above > 0)
        text += tr("\n%1 shorter, %2 longer than the histogram").arg(h.below).arg(h.above);
    setNumber(lengthFit_, fit.p_value, text);
}

void StatisticsDock::showOffsets_(const hair::OffsetProfile& p, const hair::LinearFit& fit,
                                  const hair::DistributionParams* requested)
{
    const auto n = static_cast<vtkIdType>(p.offset.size());
    auto table = vtkSmartPointer<vtkTable>::New();
    auto index = StatisticsChart::addColumn(table, "index", n);
    auto count = StatisticsChart::addColumn(table, "count", n);
    auto mean = StatisticsChart::addColumn(table, "offset_mean", n);
    auto sd = StatisticsChart::addColumn(table, "offset_sd", n);
    auto low = StatisticsChart::addColumn(table, "offset_low", n);
    auto high = StatisticsChart::addColumn(table, "offset_high", n);
    auto keyMean = StatisticsChart::addColumn(table, "key_distance_mean", n);
    auto keySd = StatisticsChart::addColumn(table, "key_distance_sd", n);
    auto valid = vtkSmartPointer<vtkCharArray>::New();
    valid->SetName("valid");
    valid->SetNumberOfValues(n);
    table->AddColumn(valid);
    for (vtkIdType i = 0; i < n; ++i)
    {
        const hair::SampleStatistics& o = p.offset[static_cast<std::size_t>(i)];
        const hair::SampleStatistics& k = p.key_distance[static_cast<std::size_t>(i)];
        const bool has = o.count > 0;
        index->SetValue(i, static_cast<double>(i));
        count->SetValue(i, static_cast<double>(o.count));
        mean->SetValue(i, o.mean);
        sd->SetValue(i, o.sd);
        // The band's edges; where no member reaches the index the mask hides the point.
        low->SetValue(i, has ? o.mean - o.sd : 0.0);
        high->SetValue(i, has ? o.mean + o.sd : 0.0);
        keyMean->SetValue(i, k.mean);
        keySd->SetValue(i, k.sd);
        valid->SetValue(i, has ? 1 : 0);
    }
    offsetTable_ = table;
    offsetBand_->SetInputData(table);
    offsetBand_->SetInputArray(0, "index");
    offsetBand_->SetInputArray(1, "offset_low");
    offsetBand_->SetInputArray(2, "offset_high");
    offsetMean_->SetInputData(table, "index", "offset_mean");
    keyDistanceMean_->SetInputData(table, "index", "key_distance_mean");
    for (vtkPlot* plot : {static_cast<vtkPlot*>(offsetBand_), offsetMean_, keyDistanceMean_})
        plot->SetVisible(n > 0);
    offsetChart_->setAxisTitles(tr("control point index"), tr("distance (%1)").arg(lengthUnit_()));
    vtkAxis* x = offsetChart_->chart()->GetAxis(vtkAxis::BOTTOM);
    if (n > 0 && n <= 24)
    {
        auto ticks = vtkSmartPointer<vtkDoubleArray>::New();
        for (vtkIdType i = 0; i < n; ++i)
            ticks->InsertNextValue(static_cast<double>(i));
        x->SetCustomTickPositions(ticks);
    }
    else
        x->SetCustomTickPositions(nullptr);
    offsetChart_->setBottomRange(-0.3, static_cast<double>(std::max<vtkIdType>(n - 1, 1)) + 0.3);
    offsetChart_->chart()->RecalculateBounds();

    // The fit in cm, beside the requested parameters, which are cm.
    const double slope = fit.slope, intercept = fit.intercept;
    offsetFit_->setProperty("value", slope);
    offsetFit_->setProperty("intercept", intercept);
    const QString unit = lengthUnit_();
    QString text;
    if (fit.points >= 2)
        text = tr("%1 %2 per control point (fit)").arg(fixedNumber(slope, 4), unit);
    else
        text = tr("no fit (fewer than two control points reached)");
    if (requested)
        text += tr(", requested %1").arg(fixedNumber(requested->offset_growth, 4));
    if (fit.points >= 2)
        text += tr("\n%1 %2 at index 1").arg(fixedNumber(intercept, 3), unit);
    if (requested)
        text +=
            tr(" (initial offset up to %1 %2)").arg(fixedNumber(requested->max_offset, 3), unit);
    offsetFit_->setText(text);
}

bool StatisticsDock::exportCsv(const QString& path)
{
    // The style's table gets hairgen's provenance sidecar when the saved style file describes it;
    // otherwise the message says why there is none.
    QString note;
    const QString error = model_->writeCsv(scope_, path, &note);
    if (!error.isEmpty())
    {
        emit errorOccurred(error);
        return false;
    }
    QString message = tr("Wrote the statistics of %1 to %2")
                          .arg(scope_ == Scope::Wisp        ? tr("the selected wisp")
                               : scope_ == Scope::Reference ? tr("the reference hair")
                                                            : tr("the whole style"),
                               path);
    if (note.isEmpty())
        message += tr(" (provenance in %1.provenance.json)").arg(path);
    else
        message += QStringLiteral(" ") + note;
    emit exported(message);
    return true;
}

bool StatisticsDock::exportPlotPng(Plot plot, const QString& path)
{
    model_->updateNow(scope_);
    refresh();
    const QString error = chart(plot)->savePng(path);
    if (!error.isEmpty())
    {
        emit errorOccurred(error);
        return false;
    }
    emit exported(tr("Saved the plot to %1").arg(path));
    return true;
}

void StatisticsDock::chooseAndExportCsv()
{
    const QString path = askSavePath(this, tr("Export Statistics"), QString(),
                                     tr("CSV tables (*.csv)"), QStringLiteral("csv"));
    if (!path.isEmpty())
        exportCsv(path);
}

void StatisticsDock::chooseAndExportPlot(Plot plot)
{
    const QString path = askSavePath(this,
                                     plot == Plot::LengthHistogram ? tr("Export Length Histogram")
                                                                   : tr("Export Offset Plot"),
                                     QString(), tr("PNG images (*.png)"), QStringLiteral("png"));
    if (!path.isEmpty())
        exportPlotPng(plot, path);
}
