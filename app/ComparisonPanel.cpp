#include "ComparisonPanel.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <QBoxLayout>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QLabel>
#include <QPushButton>
#include <QScrollArea>
#include <QSpinBox>
#include <QStringList>

#include <vtkChartXY.h>
#include <vtkDoubleArray.h>
#include <vtkPlot.h>
#include <vtkPlotPoints.h>
#include <vtkTable.h>

#include "SavePath.h"
#include "FigureLabels.h"
#include "ReferenceHair.h"
#include "StatisticsChart.h"
#include "VerticalScrollArea.h"

namespace {

constexpr int kDistanceBins = 20;

} // namespace

ComparisonPanel::ComparisonPanel(QWidget* parent) : QWidget(parent)
{
    setObjectName(QStringLiteral("comparisonPanel"));
    auto* layout = new QHBoxLayout(this);
    auto* side = new QWidget(this);
    auto* sideLayout = new QVBoxLayout(side);
    sideLayout->setContentsMargins(0, 0, 0, 0);
    status_ = valueLabel(side, "comparisonStatus");
    sideLayout->addWidget(status_);
    auto* scroll = verticalScrollArea(side);
    auto* numbers = new QWidget(scroll);
    auto* form = new QFormLayout(numbers);
    form->setContentsMargins(0, 0, 0, 0);
    form->setVerticalSpacing(3);
    aToBLabel_ = valueLabel(numbers, "nearestAToB");
    bToALabel_ = valueLabel(numbers, "nearestBToA");
    hausdorff_ = valueLabel(numbers, "hausdorff");
    lengthKs_ = valueLabel(numbers, "lengthKs");
    lengthWasserstein_ = valueLabel(numbers, "lengthWasserstein");
    relativeKs_ = valueLabel(numbers, "relativeLengthKs");
    coverage_ = valueLabel(numbers, "rootCoverage");
    jaccard_ = valueLabel(numbers, "coverageJaccard");
    pointMatch_ = valueLabel(numbers, "pointMatch");
    fitSummary_ = valueLabel(numbers, "fitSummary");
    fitLabel_ = new QLabel(tr("Fit"), numbers);
    form->addRow(fitLabel_, fitSummary_);
    form->addRow(tr("Style → reference"), aToBLabel_);
    form->addRow(tr("Reference → style"), bToALabel_);
    form->addRow(tr("Hausdorff"), hausdorff_);
    form->addRow(tr("Lengths KS"), lengthKs_);
    form->addRow(tr("Wasserstein"), lengthWasserstein_);
    form->addRow(tr("Relative KS"), relativeKs_);
    form->addRow(tr("Scalp coverage"), coverage_);
    form->addRow(tr("Jaccard"), jaccard_);
    form->addRow(tr("Points P / R / F1"), pointMatch_);
    aToBLabel_->setToolTip(tr("For each strand of the style, the RMS distance to the nearest "
                              "reference strand at matched arc lengths: mean, median, 95th "
                              "percentile, maximum"));
    bToALabel_->setToolTip(tr("For each reference strand, the RMS distance to the nearest strand "
                              "of the style"));
    lengthKs_->setToolTip(tr("Two-sample Kolmogorov-Smirnov statistic of the strand lengths and "
                             "its asymptotic p-value"));
    pointMatch_->setToolTip(tr("Points along both sets' strands: a point matches when a point of "
                               "the other set lies within d and its direction differs by at most "
                               "theta. Precision: the style's points that match; recall: the "
                               "reference's; F1 their harmonic mean"));
    fitSummary_->setToolTip(tr("What the last Tools > Fit Wisps to Reference... found"));
    coverage_->setToolTip(tr("Fraction of the scalp's area covered by triangles with at least one "
                             "root of the style, of the reference, of both"));
    scroll->setWidget(numbers);
    sideLayout->addWidget(scroll, 1);
    // The comparison's settings, hairgen compare's --samples and --off-scalp-tolerance.
    auto* settings = new QFormLayout;
    settings->setContentsMargins(0, 0, 0, 0);
    samples_ = new QSpinBox(side);
    samples_->setObjectName(QStringLiteral("compareSamples"));
    samples_->setRange(hair::min_compare_samples, hair::max_compare_samples);
    samples_->setValue(hair::CompareOptions{}.samples);
    samples_->setToolTip(tr("K: every strand is resampled at K arc-length fractions, root to tip, "
                            "before the nearest strands are found (hairgen compare --samples)"));
    tolerance_ = new QDoubleSpinBox(side);
    tolerance_->setObjectName(QStringLiteral("compareOffScalpTolerance"));
    tolerance_->setRange(0.0, 10.0);
    tolerance_->setDecimals(4);
    tolerance_->setSingleStep(0.01);
    tolerance_->setSuffix(QStringLiteral(" cm"));
    tolerance_->setValue(hair::CompareOptions{}.off_scalp_tolerance_cm);
    tolerance_->setToolTip(tr("A root farther than this from the scalp counts as off the scalp "
                              "(hairgen compare --off-scalp-tolerance)"));
    settings->addRow(tr("Samples per strand (K)"), samples_);
    settings->addRow(tr("Off-scalp tolerance"), tolerance_);
    sideLayout->addLayout(settings);
    connect(samples_, qOverload<int>(&QSpinBox::valueChanged), this, &ComparisonPanel::refresh);
    connect(tolerance_, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
            &ComparisonPanel::refresh);
    auto* buttons = new QHBoxLayout;
    buttons->setSpacing(4);
    compare_ = new QPushButton(tr("Compare"), side);
    compare_->setObjectName(QStringLiteral("compare"));
    compare_->setToolTip(tr("Generate the whole style and compare it with the reference hair "
                            "(hairgen compare's figures)"));
    exportJson_ = new QPushButton(tr("Export JSON..."), side);
    exportJson_->setObjectName(QStringLiteral("exportComparisonJson"));
    exportCsv_ = new QPushButton(tr("Export CSV..."), side);
    exportCsv_->setObjectName(QStringLiteral("exportComparisonCsv"));
    buttons->addWidget(compare_);
    buttons->addWidget(exportJson_);
    buttons->addWidget(exportCsv_);
    sideLayout->addLayout(buttons);
    // Its figures' width up to 420 pixels, less on a narrow window (the rows wrap, see
    // valueLabel): the dock must fit between the side docks on a 1280-pixel screen.
    side->setMinimumWidth(300);
    side->setMaximumWidth(420);
    layout->addWidget(side, 0);

    chart_ = new StatisticsChart(this);
    chart_->setObjectName(QStringLiteral("distanceChart"));
    chart_->setLegendCorner(Qt::TopRightCorner);
    chart_->setToolTip(tr("The fraction of each set's strands per nearest-strand distance bin"));
    layout->addWidget(chart_, 1);
    aToB_ = chart_->chart()->AddPlot(vtkChart::LINE);
    aToB_->SetColor(20, 80, 170, 255);
    aToB_->SetWidth(2.0f);
    aToB_->SetLabel("style to reference");
    bToA_ = chart_->chart()->AddPlot(vtkChart::LINE);
    bToA_->SetColor(20, 160, 170, 255);
    bToA_->SetWidth(2.0f);
    bToA_->SetLabel("reference to style");
    for (vtkPlot* p : {aToB_, bToA_})
        if (auto* points = vtkPlotPoints::SafeDownCast(p))
        {
            points->SetMarkerStyle(vtkPlotPoints::CIRCLE);
            points->SetMarkerSize(5.0f);
        }

    connect(compare_, &QPushButton::clicked, this, &ComparisonPanel::compareRequested);
    connect(exportJson_, &QPushButton::clicked, this,
            [this] { chooseAndExport(QStringLiteral("json")); });
    connect(exportCsv_, &QPushButton::clicked, this,
            [this] { chooseAndExport(QStringLiteral("csv")); });
    refresh();
}

ComparisonPanel::~ComparisonPanel() = default;

void ComparisonPanel::setReference(ReferenceHair* reference)
{
    if (reference_)
        disconnect(reference_, nullptr, this, nullptr);
    reference_ = reference;
    if (reference_)
    {
        connect(reference_, &ReferenceHair::comparisonChanged, this, &ComparisonPanel::refresh);
        connect(reference_, &ReferenceHair::changed, this, &ComparisonPanel::refresh);
    }
    refresh();
}

void ComparisonPanel::showSummary_(QLabel* label, const hair::DistanceSummary& d,
                                   const QString& unit)
{
    label->setProperty("median", d.median);
    label->setProperty("p95", d.p95);
    label->setProperty("max", d.max);
    setNumber(label, d.mean,
              tr("mean %1 %5, median %2, p95 %3, max %4")
                  .arg(significantNumber(d.mean), significantNumber(d.median),
                       significantNumber(d.p95), significantNumber(d.max), unit));
}

hair::CompareOptions ComparisonPanel::compareOptions() const
{
    hair::CompareOptions options;
    options.samples = samples_->value();
    options.off_scalp_tolerance_cm = tolerance_->value();
    return options;
}

void ComparisonPanel::setCompareOptions(const hair::CompareOptions& options)
{
    samples_->setValue(options.samples);
    tolerance_->setValue(options.off_scalp_tolerance_cm);
}

void ComparisonPanel::refresh()
{
    const bool loaded = reference_ && reference_->isLoaded();
    const auto c = loaded ? reference_->comparison() : nullptr;
    compare_->setEnabled(loaded);
    exportJson_->setEnabled(c != nullptr);
    exportCsv_->setEnabled(c != nullptr);
    const auto fit = loaded ? reference_->lastFit() : nullptr;
    fitLabel_->setVisible(fit != nullptr);
    fitSummary_->setVisible(fit != nullptr);
    if (fit)
    {
        const hair::FitReport& r = fit->report;
        const hair::RootAttachment& roots = r.roots;
        const std::uint64_t leftOut = r.reference_strands - r.fitted_strands;
        fitSummary_->setProperty("fitted", static_cast<qulonglong>(r.fitted_strands));
        fitSummary_->setProperty("key_rms_max", r.key_rms_max_cm);
        setNumber(
            fitSummary_, static_cast<double>(r.wisps.size()),
            tr("%1 wisps (seed %2) from %3 of %4 strands; left out %5 (off the scalp %6%7, "
               "short %8, unreached %9); key strands RMS mean %10, max %11 cm, %12 over "
               "%13 cm%14")
                .arg(r.wisps.size())
                .arg(fit->options.seed)
                .arg(r.fitted_strands)
                .arg(r.reference_strands)
                .arg(leftOut)
                .arg(roots.off_scalp.size())
                .arg(roots.snapped && !roots.off_scalp.empty() ? tr(", snapped") : QString())
                .arg(roots.short_strands.size() + roots.zero_length.size())
                .arg(r.unreached.size())
                .arg(significantNumber(r.key_rms_mean_cm), significantNumber(r.key_rms_max_cm))
                .arg(r.keys_over_tolerance)
                .arg(significantNumber(fit->options.key_tolerance_cm))
                .arg(reference_->isFitCurrent() ? QString() : tr(" (the style was edited since)")));
    }
    for (QLabel* l : {aToBLabel_, bToALabel_, hausdorff_, lengthKs_, lengthWasserstein_,
                      relativeKs_, coverage_, jaccard_, pointMatch_})
        if (!c)
            clearNumber(l);
    aToB_->SetVisible(c != nullptr);
    bToA_->SetVisible(c != nullptr);
    if (!loaded)
        status_->setText(
            tr("Import reference hair (File > Import Reference Hair...) to compare the "
               "style with it."));
    else if (!c)
        status_->setText(tr("Press Compare to compare the whole style (A) with %1 (B).")
                             .arg(QFileInfo(reference_->path()).fileName()));
    else
    {
        // compare_hair reports every length in cm, whatever the head's unit.
        const QString unit = tr("cm");
        status_->setText(
            (reference_->isComparisonCurrent()
                 ? tr("The style (A, %1 strands) against the reference (B, %2 strands), in %3.")
                 : tr("Out of date (the style or the reference changed since): the style (A, %1 "
                      "strands) against the reference (B, %2 strands), in %3. Compare again."))
                .arg(c->strands_a)
                .arg(c->strands_b)
                .arg(unit) +
            tr(" K = %1, off-scalp tolerance %2 cm.")
                .arg(c->options.samples)
                .arg(c->options.off_scalp_tolerance_cm) +
            (c->options.samples != samples_->value() ||
                     c->options.off_scalp_tolerance_cm != tolerance_->value()
                 ? tr(" Compare again for the settings below.")
                 : QString()));
        const hair::StrandDistances& d = c->distances;
        showSummary_(aToBLabel_, d.a_to_b.summary, unit);
        showSummary_(bToALabel_, d.b_to_a.summary, unit);
        setNumber(
            hausdorff_, d.hausdorff,
            tr("%1 %2 (symmetric mean %3)")
                .arg(significantNumber(d.hausdorff), unit, significantNumber(d.symmetric.mean)));
        const hair::DistributionDistance& a = c->lengths.absolute;
        lengthKs_->setProperty("p_value", a.ks_p_value);
        setNumber(
            lengthKs_, a.ks_statistic,
            tr("D %1, p %2").arg(significantNumber(a.ks_statistic), pValueText(a.ks_p_value)));
        setNumber(lengthWasserstein_, a.wasserstein,
                  tr("%1 %2 (mean lengths %3 and %4)")
                      .arg(significantNumber(a.wasserstein), unit,
                           significantNumber(c->lengths.a.mean),
                           significantNumber(c->lengths.b.mean)));
        const hair::DistributionDistance& r = c->lengths.relative;
        relativeKs_->setProperty("wasserstein", r.wasserstein);
        setNumber(relativeKs_, r.ks_statistic,
                  tr("D %1, p %2, Wasserstein %3 (L / mean L)")
                      .arg(significantNumber(r.ks_statistic), pValueText(r.ks_p_value),
                           significantNumber(r.wasserstein)));
        const hair::RootCoverage& cov = c->coverage;
        coverage_->setProperty("fraction_b", cov.fraction_b);
        coverage_->setProperty("fraction_both", cov.fraction_both);
        setNumber(
            coverage_, cov.fraction_a,
            tr("style %1 %, reference %2 %, both %3 % of %4 cm²; off the scalp: %5 and %6 roots")
                .arg(significantNumber(100.0 * cov.fraction_a, 3),
                     significantNumber(100.0 * cov.fraction_b, 3),
                     significantNumber(100.0 * cov.fraction_both, 3),
                     significantNumber(cov.scalp_area_cm2, 4))
                .arg(cov.off_scalp_a)
                .arg(cov.off_scalp_b));
        setNumber(jaccard_, cov.jaccard, significantNumber(cov.jaccard));
        if (c->point_match && !c->point_match->scores.empty())
        {
            QStringList lines;
            const auto& scores = c->point_match->scores;
            for (std::size_t i = 0; i < scores.size(); ++i)
            {
                const hair::PointMatchScore& m = scores[i];
                const QByteArray key = QByteArray::number(static_cast<qulonglong>(i));
                pointMatch_->setProperty("precision_" + key, m.precision);
                pointMatch_->setProperty("recall_" + key, m.recall);
                pointMatch_->setProperty("f1_" + key, m.f1);
                lines << tr("%1 mm, %2°: %3 / %4 / %5")
                             .arg(significantNumber(10.0 * m.threshold.distance_cm),
                                  significantNumber(m.threshold.angle_deg),
                                  significantNumber(m.precision, 3), significantNumber(m.recall, 3),
                                  significantNumber(m.f1, 3));
            }
            setNumber(pointMatch_, scores.front().f1, lines.join(QLatin1Char('\n')));
        }
        else
        {
            setNoNumber(pointMatch_, tr("not measured"));
        }

        // The distance distributions: equal bins over [0, the largest distance].
        const double top = std::isfinite(d.hausdorff) && d.hausdorff > 0.0 ? d.hausdorff : 1.0;
        hair::Histogram ha = hair::make_histogram(0.0, top, kDistanceBins);
        hair::Histogram hb = ha;
        for (double v : d.a_to_b.distance)
            ha.add(v);
        for (double v : d.b_to_a.distance)
            hb.add(v);
        auto table = vtkSmartPointer<vtkTable>::New();
        auto centre = StatisticsChart::addColumn(table, "distance", kDistanceBins);
        auto fa = StatisticsChart::addColumn(table, "a_to_b", kDistanceBins);
        auto fb = StatisticsChart::addColumn(table, "b_to_a", kDistanceBins);
        const double na = std::max<double>(1.0, static_cast<double>(d.a_to_b.distance.size()));
        const double nb = std::max<double>(1.0, static_cast<double>(d.b_to_a.distance.size()));
        for (int i = 0; i < kDistanceBins; ++i)
        {
            const auto k = static_cast<std::size_t>(i);
            centre->SetValue(i, 0.5 * (ha.bin_lower(i) + ha.bin_upper(i)));
            fa->SetValue(i, static_cast<double>(ha.counts[k]) / na);
            fb->SetValue(i, static_cast<double>(hb.counts[k]) / nb);
        }
        table_ = table;
        aToB_->SetInputData(table, "distance", "a_to_b");
        bToA_->SetInputData(table, "distance", "b_to_a");
        chart_->setAxisTitles(tr("nearest-strand distance (%1)").arg(unit),
                              tr("fraction of strands"));
        chart_->setBottomRange(0.0, top);
        chart_->chart()->RecalculateBounds();
    }
    chart_->render();
}

bool ComparisonPanel::exportComparison(const QString& path)
{
    QString note;
    const QString error = reference_ ? reference_->writeComparison(path, &note)
                                     : tr("There is no reference hair to compare with.");
    if (!error.isEmpty())
    {
        emit errorOccurred(error);
        return false;
    }
    QString message = tr("Wrote the comparison to %1").arg(path);
    if (!note.isEmpty())
        message += QStringLiteral(" ") + note;
    else if (!path.endsWith(".json", Qt::CaseInsensitive))
        message += tr(" (provenance in %1.provenance.json)").arg(path);
    emit exported(message);
    return true;
}

void ComparisonPanel::chooseAndExport(const QString& extension)
{
    const QString path = askSavePath(
        this, tr("Export Comparison"), QString(),
        extension == "json" ? tr("JSON files (*.json)") : tr("CSV tables (*.csv)"), extension);
    if (!path.isEmpty())
        exportComparison(path);
}
