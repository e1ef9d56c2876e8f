#pragma once

#include <QImage>
#include <QString>
#include <QWidget>

#include <vtkSmartPointer.h>

class QVTKOpenGLNativeWidget;
class vtkChartXY;
class vtkContextView;
class vtkGenericOpenGLRenderWindow;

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
    QVTKOpenGLNativeWidget* vtkWidget() const { return vtkWidget_; }

    //! Axis titles (with their units), bottom and left.
    void setAxisTitles(const QString& bottom, const QString& left);
    //! Where the legend sits inside the plot area (where the plots leave room).
    void setLegendCorner(Qt::Corner corner);
    //! Fixes the bottom axis to [lo, hi]; an empty range lets it follow the plots.
    void setBottomRange(double lo, double hi);

    //! Redraws now (a hidden chart draws when it is next shown).
    void render();
    //! The chart as drawn, at the widget's size in device pixels.
    QImage grabImage();
    //! Writes grabImage() as PNG. Returns an empty string on success, else the reason in words.
    QString savePng(const QString& path);

private:
    QVTKOpenGLNativeWidget* vtkWidget_;
    vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
    vtkSmartPointer<vtkContextView> view_;
    vtkSmartPointer<vtkChartXY> chart_;
};
