#pragma once

#include <memory>
#include <vector>

#include <QDialog>
#include <QFutureWatcher>
#include <QImage>
#include <QString>

#include <glm/vec3.hpp>

#include "hair/head/head.h"
#include "hair/style/scalp_fill.h"
#include "hair/style/style_document.h"

class QButtonGroup;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QRadioButton;
class QSpinBox;
class QTimer;

//! Tools > Fill Scalp... (issue 13): the scalp divided into N wisps of near-equal area, each with
//! a key strand combed by gravity, a parting and a flow (hair::fill_wisps). The fields: wisp
//! count, key strand length (cm), parting (centre, left, right, none, or along the triangles
//! selected when the dialog opened: a strip painted with the selection brush,
//! hair::parting_line_from_triangles), flow (back, forward, down), seed, and whether the wisps replace every wisp or fill only the scalp no wisp covers.
//! A preview picture (a three-quarter view from the front left: the head, each wisp's triangles
//! in its colour, the key strands) follows the fields, computed off the GUI thread 300 ms after
//! the last change. OK hands the wisps to the window, which applies them as one undo step
//! (StyleSession::fillScalp); Cancel changes nothing.
class FillScalpDialog : public QDialog
{
    Q_OBJECT

public:
    //! `selection`: the triangles selected in the view, offered as a drawn parting.
    FillScalpDialog(std::shared_ptr<const hair::Head> head, hair::StyleDocument doc,
                    QWidget* parent = nullptr, std::vector<std::uint32_t> selection = {});
    ~FillScalpDialog() override;

    //! The options the fields describe.
    hair::FillOptions options() const;
    bool replaceAll() const;

    void setWispCount(int count);
    void setLengthCm(double cm);
    void setParting(hair::PartingPreset parting);
    //! Parts along the selected triangles (false, changing nothing, when they make no line:
    //! drawnPartingError() says why).
    bool setDrawnParting();
    //! The parting line the selection makes (empty when it makes none).
    const std::vector<glm::dvec3>& drawnParting() const { return drawnLine_; }
    QString drawnPartingError() const { return drawnError_; }
    //! "back", "forward" or "down".
    void setFlow(const QString& flow);
    void setReplaceAll(bool replace);

    //! The wisps of the current fields: the preview's when it is current, else computed now.
    //! Empty (with errorText()) when the fill is refused.
    std::vector<hair::Wisp> wisps();
    //! Why the last fill was refused (empty when it was not).
    QString errorText() const { return error_; }
    //! The preview is of the current fields (no change waits, nothing is computing).
    bool isPreviewCurrent() const;
    const QImage& previewImage() const { return image_; }
    //! How many previews have been computed (each parameter change debounced to one).
    int previewCount() const { return previews_; }

signals:
    //! A new preview is shown.
    void previewChanged();

private:
    struct Result
    {
        int serial{0};
        std::vector<hair::Wisp> wisps;
        QString error;
    };
    static Result compute_(std::shared_ptr<const hair::Head> head, hair::StyleDocument doc,
                           hair::FillOptions options, bool replaceAll, int serial);
    void changed_();
    void start_();
    void finished_();
    void render_();

    std::shared_ptr<const hair::Head> head_;
    hair::StyleDocument doc_;
    QSpinBox* count_;
    QDoubleSpinBox* length_;
    QComboBox* parting_;
    QComboBox* flow_;
    QSpinBox* seed_;
    QRadioButton* replace_;
    QRadioButton* free_;
    QLabel* preview_;
    QLabel* status_;
    QTimer* debounce_;
    QFutureWatcher<Result> watcher_;
    int serial_{0};   //!< of the fields now
    int running_{-1}; //!< serial being computed, -1 = none
    Result shown_;    //!< the last result
    QImage image_;
    int previews_{0};
    QString error_;
    std::vector<glm::dvec3> drawnLine_;
    QString drawnError_;
};
