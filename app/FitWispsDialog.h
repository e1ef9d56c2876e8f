#pragma once

#include <cstdint>

#include <QDialog>
#include <QString>

#include "hair/fit/style_fit.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QSpinBox;
class SeedEdit;

//! Tools > Fit Wisps to Reference... (issue 14): the settings of hair::fit_style for the
//! reference hair loaded (`hairgen fit`'s options): the number of wisps K, the seed, the root
//! tolerance (cm) and whether roots off the scalp are snapped onto it or left out, what each key
//! strand follows (the mean of its wisp's strands or their medoid) and within what RMS distance
//! (cm), the clustering's restarts and the weight of shape against root position. OK is refused,
//! with the reason under the fields, for options fit_style refuses or more wisps than the
//! reference has strands; the window then runs the fit (MainWindow::fitWispsToReference).
class FitWispsDialog : public QDialog
{
    Q_OBJECT

public:
    //! `referenceName` and `strands`: the reference hair's file name and strand count, shown and
    //! checked against K; `wisps`: the K offered first.
    FitWispsDialog(const QString& referenceName, std::uint64_t strands, int wisps,
                   QWidget* parent = nullptr);

    //! The options the fields describe (no progress callback, threads 0, the default name).
    hair::FitOptions options() const;
    //! Shows `options` in the fields (tests; the window restores the last fit's).
    void setOptions(const hair::FitOptions& options);
    //! Why OK is refused now (empty when it is not).
    QString problem() const;

public slots:
    void accept() override;

private:
    void update_();

    std::uint64_t strands_;
    QSpinBox* wisps_;
    SeedEdit* seed_;
    QDoubleSpinBox* rootTolerance_;
    QCheckBox* snap_;
    QComboBox* key_;
    QDoubleSpinBox* keyTolerance_;
    QSpinBox* restarts_;
    QDoubleSpinBox* shapeWeight_;
    QLabel* status_;
};
