#pragma once

#include <QDockWidget>
#include <QHash>
#include <QPointer>
#include <QString>

#include <vtkSmartPointer.h>

#include "StatisticsModel.h"

class ComparisonPanel;
class QBoxLayout;
class QComboBox;
class QTabWidget;
class QLabel;
class QPushButton;
class StatisticsChart;
class vtkPlot;
class vtkPlotArea;
class vtkPlotBar;
class vtkTable;

//! Statistics you can see: the figures of the selected wisp, of the whole style or of the
//! reference hair (scope switch; for the reference only the figures of any hair apply: strand
//! and point counts, the length histogram without an expected distribution, the roots on the
//! scalp; see showReference_),
//! from StatisticsModel (libhair's statistics functions): strand count, area, requested and
//! achieved density, key strand length; the member length histogram with the counts the requested
//! truncated Gaussian expects per bin drawn over it, and its chi-square fit; the offset from the
//! key strand at each control point index (mean, +-1 sd) with the fitted growth. Exports the
//! figures as CSV (libhair's writer) and each plot as PNG; failures are reported through
//! errorOccurred, in plain words. Each number label holds the figure it shows, unrounded, in its
//! "value" property.
class StatisticsDock : public QDockWidget
{
    Q_OBJECT

public:
    using Scope = StatisticsModel::Scope;
    enum class Plot
    {
        LengthHistogram,
        Offsets
    };

    explicit StatisticsDock(StatisticsModel* model, QWidget* parent = nullptr);
    ~StatisticsDock() override;

    StatisticsModel* model() const { return model_; }
    Scope scope() const { return scope_; }
    void setScope(Scope scope);

    StatisticsChart* chart(Plot plot) const;
    //! The Comparison tab (the style against the reference hair).
    ComparisonPanel* comparisonPanel() const { return comparison_; }
    //! Shows the Statistics (0) or the Comparison (1) tab.
    void showTab(int index);
    int currentTab() const;
    //! The plots, for tests: their input tables hold what is drawn.
    vtkPlotBar* lengthBars() const { return lengthBars_; }
    vtkPlot* expectedCurve() const { return expectedCurve_; }
    vtkPlot* offsetMean() const { return offsetMean_; }
    vtkPlotArea* offsetBand() const { return offsetBand_; }
    vtkPlot* keyDistanceMean() const { return keyDistanceMean_; }
    //! Milliseconds the last refresh of the labels and plots took (the figures were computed by
    //! then).
    double lastRefreshMs() const { return refreshMs_; }

    //! Writes the figures of the current scope as CSV (StatisticsModel::writeCsv). Returns whether
    //! the file was written; a failure emits errorOccurred.
    bool exportCsv(const QString& path);
    //! Writes one plot as PNG at its size on screen. Returns whether it was written; a failure
    //! emits errorOccurred.
    bool exportPlotPng(Plot plot, const QString& path);

public slots:
    //! Ask for a file name, then export (File > Export Statistics and the dock's buttons).
    void chooseAndExportCsv();
    void chooseAndExportPlot(Plot plot);
    //! Shows the model's figures of the current scope.
    void refresh();

signals:
    void errorOccurred(const QString& message);
    //! A file was written (for the status bar).
    void exported(const QString& message);

private:
    void updateDemand_();
    void showNothing_(const QString& why);
    void showWisp_(const hair::WispStatistics& w);
    void showStyle_(const hair::StyleStatistics& s);
    void showReference_(const hair::ReferenceStatistics& r);
    //! The row titles for the scope shown (the reference's rows hold other figures).
    void setRowTitles_(bool reference);
    void showHistogram_(const hair::Histogram& h, const hair::GoodnessOfFit& fit, bool relative);
    void showOffsets_(const hair::OffsetProfile& p, const hair::LinearFit& fit,
                      const hair::DistributionParams* requested);
    //! The shape operators' figures (issue 13): those of the enabled operators beside their
    //! parameters (`requested`: the wisp's; null for the style, `any`: some wisp has one on).
    void showShape_(const hair::ShapeFigures& f, const hair::ShapeOperators* requested, bool any);
    QString lengthUnit_() const;

    QPointer<StatisticsModel> model_; //!< may go first when both are children of one window
    Scope scope_{Scope::Wisp};
    bool shown_{false};
    double refreshMs_{0.0};

    QBoxLayout* layout_;
    QTabWidget* tabs_;
    QHash<QLabel*, QLabel*> rowTitles_; //!< each figure's title beside it
    ComparisonPanel* comparison_;
    QComboBox* scopeBox_;
    QLabel* title_;
    QLabel* strandCount_;
    QLabel* area_;
    QLabel* requestedDensity_;
    QLabel* achievedDensity_;
    QLabel* keyLength_;
    QLabel* lengthFit_;
    QLabel* offsetFit_;
    QLabel* headFigures_{nullptr};
    QLabel* shapeFigures_;
    QLabel* status_;
    StatisticsChart* lengthChart_;
    StatisticsChart* offsetChart_;
    QPushButton* exportCsv_;
    QPushButton* exportLength_;
    QPushButton* exportOffsets_;

    vtkSmartPointer<vtkTable> lengthTable_;
    vtkSmartPointer<vtkTable> offsetTable_;
    vtkPlotBar* lengthBars_{nullptr};
    vtkPlot* expectedCurve_{nullptr};
    vtkPlotArea* offsetBand_{nullptr};
    vtkPlot* offsetMean_{nullptr};
    vtkPlot* keyDistanceMean_{nullptr};
};
