#pragma once

#include <cstdint>
#include <optional>

#include <QDockWidget>

class DistributionParamsForm;
class QLabel;
class SeedEdit;
class StyleSession;

//! The selected wisp's distribution parameters and seed, with its strand count and achieved
//! density. Each committed change is one StyleSession::setParams / setWispSeed (one undo step;
//! the session regenerates that wisp at once); a change the session refuses is shown reverted.
//! Disabled while no wisp is selected.
class WispParamsDock : public QDockWidget
{
    Q_OBJECT

public:
    explicit WispParamsDock(StyleSession* session, QWidget* parent = nullptr);

    std::optional<std::uint32_t> wisp() const { return wisp_; }

public slots:
    //! Shows wisp `id` (nothing when it does not exist).
    void setWisp(std::uint32_t id);
    void clearWisp();

private:
    void refresh_();
    void refreshCounts_();

    StyleSession* session_;
    std::optional<std::uint32_t> wisp_;
    QLabel* title_;
    DistributionParamsForm* form_;
    SeedEdit* seed_;
    QLabel* strandCount_;
    QLabel* achievedDensity_;
};
