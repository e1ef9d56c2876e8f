#pragma once

#include <QPointer>
#include <QWidget>

#include <vtkSmartPointer.h>

#include "hair/analysis/hair_compare.h"

class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QSpinBox;
class ReferenceHair;
class StatisticsChart;
class vtkPlot;
class vtkTable;

namespace hair {
struct DistanceSummary;
struct Histogram;
} // namespace hair

//! The Comparison tab of the statistics dock: the style against the reference hair, as
//! `hairgen compare` computes it (hair::compare_hair): the
//! nearest-strand distance at matched arc lengths both ways (mean, median, 95th percentile,
//! maximum) and the Hausdorff distance, the length distributions' Kolmogorov-Smirnov statistic
//! and p-value and 1-Wasserstein distance (absolute and relative lengths), and the roots' scalp
//! coverage with its Jaccard index, the point precision, recall and F1 at each threshold of the
//! point match (hair::point_match), and, after Tools > Fit Wisps to Reference..., what the fit
//! found (ReferenceHair::lastFit: wisps, strands used and left out, key strand RMS); a chart of the nearest-distance distributions (the fraction
//! of each set's strands per distance bin, hair::Histogram). Compare asks the window to run the
//! comparison (compareRequested: on a worker thread, with progress and cancel); the exports write
//! hair::write_comparison's JSON or CSV, the files `hairgen compare --out` writes. Each number
//! label holds its figure, unrounded, in its "value" property.
class ComparisonPanel : public QWidget
{
    Q_OBJECT

public:
    explicit ComparisonPanel(QWidget* parent = nullptr);
    ~ComparisonPanel() override;

    void setReference(ReferenceHair* reference);
    ReferenceHair* reference() const { return reference_; }

    StatisticsChart* chart() const { return chart_; }
    //! The distance plots (their input table holds the fractions drawn), for tests.
    vtkPlot* aToBCurve() const { return aToB_; }
    vtkPlot* bToACurve() const { return bToA_; }

    //! The settings the next Compare uses (the panel's K and off-scalp tolerance, hairgen
    //! compare's --samples and --off-scalp-tolerance; threads 0), and setting them (tests).
    hair::CompareOptions compareOptions() const;
    void setCompareOptions(const hair::CompareOptions& options);

    //! Writes the last comparison (ReferenceHair::writeComparison); a failure emits errorOccurred.
    bool exportComparison(const QString& path);

public slots:
    void refresh();
    //! Asks for a .json or .csv file name, then exports.
    void chooseAndExport(const QString& extension);

signals:
    void compareRequested();
    void errorOccurred(const QString& message);
    void exported(const QString& message);

private:
    void showSummary_(QLabel* label, const hair::DistanceSummary& d, const QString& unit);

    QPointer<ReferenceHair> reference_;
    QLabel* status_;
    QLabel* aToBLabel_;
    QLabel* bToALabel_;
    QLabel* hausdorff_;
    QLabel* lengthKs_;
    QLabel* lengthWasserstein_;
    QLabel* relativeKs_;
    QLabel* coverage_;
    QLabel* jaccard_;
    QLabel* pointMatch_;
    QLabel* fitLabel_;
    QLabel* fitSummary_;
    QSpinBox* samples_;
    QDoubleSpinBox* tolerance_;
    QPushButton* compare_;
    QPushButton* exportJson_;
    QPushButton* exportCsv_;
    StatisticsChart* chart_;
    vtkSmartPointer<vtkTable> table_;
    vtkPlot* aToB_{nullptr};
    vtkPlot* bToA_{nullptr};
};
