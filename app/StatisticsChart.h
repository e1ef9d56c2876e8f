#pragma once

#include <QImage>
#include <QRectF>
#include <QString>
#include <QWidget>

#include <vtkSmartPointer.h>

class QVTKOpenGLNativeWidget;
class vtkChartXY;
class vtkContextView;
class vtkDoubleArray;
class vtkGenericOpenGLRenderWindow;
class vtkTable;

//! One VTK chart (vtkChartXY in a vtkContextView) drawn in a QVTKOpenGLNativeWidget: the plots of
//! the statistics dock. The chart's owner adds plots and sets their tables; render() redraws.
//! Mouse: VTK's chart interaction (wheel zooms, drag pans, a hover shows a plot's value).
class StatisticsChart : public QWidget
{
    Q_OBJECT

public:
    explicit StatisticsChart(QWidget* parent = nullptr);
    ~StatisticsChart() override;

    vtkChartXY* chart() const;
    //! Adds a column `name` of `rows` doubles (their values still to be set) to `table`, a plot's
    //! input, and returns it.
    static vtkSmartPointer<vtkDoubleArray> addColumn(vtkTable* table, const char* name,
                                                     vtkIdType rows);
    QVTKOpenGLNativeWidget* vtkWidget() const { return vtkWidget_; }

    //! Axis titles (with their units), bottom and left.
    void setAxisTitles(const QString& bottom, const QString& left);
    //! Where the legend sits inside the plot area. A legend at the top gets room of its own:
    //! render() raises the top of the left axis so that every plot stays below the legend.
    void setLegendCorner(Qt::Corner corner);
    //! Fixes the bottom axis to [lo, hi]; an empty range lets it follow the plots.
    void setBottomRange(double lo, double hi);

    //! Redraws now (a hidden chart draws when it is next shown), the left axis first fitted to
    //! the visible plots with the legend's room above them (setLegendCorner).
    void render();
    //! The legend's box and the plot area (inside the axes) in the chart's scene, pixels from the
    //! bottom-left corner, as last laid out; empty before the chart was first drawn.
    QRectF legendRect() const;
    QRectF plotRect() const;
    //! The chart as drawn, at the widget's size in device pixels.
    QImage grabImage();
    //! Writes grabImage() as PNG. Returns an empty string on success, else the reason in words.
    QString savePng(const QString& path);

protected:
    //! A new size or the first show draws again, the legend's room fitted to it.
    void resizeEvent(QResizeEvent* event) override;
    void showEvent(QShowEvent* event) override;

private:
    //! For a legend at the top: the left axis from min(0, lowest value) to where the highest
    //! value of the visible plots ends below the legend. Else the axis follows the plots.
    //! Returns whether the axis changed.
    bool keepLegendClear_();

    class LegendProbe;

    QVTKOpenGLNativeWidget* vtkWidget_;
    vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
    vtkSmartPointer<vtkContextView> view_;
    vtkSmartPointer<vtkChartXY> chart_;
    vtkSmartPointer<LegendProbe> legendProbe_;
};
