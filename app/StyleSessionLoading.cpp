// StyleSession's documents: new, open (hair::open_style, then every wisp generated), adopt,
// save, import. The default head and style are the data folder's.

#include "StyleSession.h"

#include <chrono>
#include <filesystem>
#include <optional>
#include <utility>

#include <QFileInfo>

#include "hair/base/data_folder.h"
#include "hair/base/errors.h"
#include "hair/style/style_json.h"
#include "hair/generation/wisp_generator.h"
#include "hair/style/open_style.h"
#include "hair/style/style_editing.h"

namespace fs = std::filesystem;

namespace {

//! A new style's name until it is saved (StyleSession::saveStyle names it after its file).
constexpr const char* kUntitledName = "untitled";

std::string toStd(const QString& s)
{
    return s.toUtf8().toStdString();
}

} // namespace

std::shared_ptr<hair::Head> StyleSession::loadDefaultHead()
{
    return std::make_shared<hair::Head>(hair::Head::load(
        (hair::data_folder() / "mannequin_head.obj").string(), hair::LengthUnit{"cm", 1.0}));
}

QString StyleSession::defaultStylePath()
{
    return QString::fromStdString((hair::data_folder() / "styles" / "smooth_medium.json").string());
}

void StyleSession::reset_(std::shared_ptr<hair::Head> head, hair::StyleDocument doc,
                          std::map<std::uint32_t, hair::HairStrands> strands, const QString& path,
                          double generationMs)
{
    undo_.clear();
    historyLost_ = false; // a pending clear of a lost history has nothing left to clear
    head_ = std::move(head);
    doc_ = std::move(doc);
    cache_.reset(std::move(strands), doc_);
    hidden_.clear();
    openDrag_.reset();
    lastResetGenerationMs_ = generationMs;
    undo_.setClean();
    const bool pathChanged = filePath_ != path;
    filePath_ = path;
    emit documentReset();
    emit defaultsChanged();
    if (pathChanged)
        emit filePathChanged(filePath_);
}

void StyleSession::newStyle(std::shared_ptr<hair::Head> head)
{
    if (!head)
        throw hair::InvalidInputException("a new style needs a head");
    hair::StyleDocument doc = hair::edit::new_document(*head, kUntitledName);
    reset_(std::move(head), std::move(doc), {}, QString(), 0.0);
}

void StyleSession::openStyle(const QString& path, const QString& headPath)
{
    adoptStyle(loadStyle(path, headPath, cache_.fraction(), {}, false, cache_.memoryBudget()));
}

StyleSession::LoadedStyle StyleSession::loadStyle(const QString& path, const QString& headPath,
                                                  double fraction, const Progress& progress,
                                                  bool acceptChangedHead,
                                                  std::uint64_t memoryBudget)
{
    const std::string stylePath = toStd(path);
    // libhair's rule (hair/style/open_style.h), as hairgen and the Python module follow it. A
    // head the user located is taken as it is: the prompt has asked where the head is, not
    // whether to use it.
    hair::StyleHeadOptions options;
    options.head_path = toStd(headPath);
    options.default_head_path = (hair::data_folder() / "mannequin_head.obj").string();
    options.accept_changed_head = acceptChangedHead || !headPath.isEmpty();
    std::optional<hair::StyleOnHead> opened;
    try
    {
        opened = hair::open_style(stylePath, options);
    }
    catch (const hair::HeadNotFoundException& e)
    {
        throw HeadNotFound(e);
    }
    catch (const hair::HeadChangedException& e)
    {
        throw HeadChanged(e);
    }
    hair::StyleDocument doc = std::move(opened->doc);
    auto head = std::make_shared<hair::Head>(std::move(opened->head));
    const bool headChanged = opened->head_reference_changed;
    const std::string headFile = head->source_path();

    std::map<std::uint32_t, hair::HairStrands> strands;
    double ms = 0.0;
    try
    {
        // The wisps are generated one by one below, each within the budget: the whole style must
        // fit it too.
        hair::GenerationOptions whole;
        whole.strand_fraction = fraction;
        whole.memory_budget_bytes = memoryBudget;
        hair::check_memory_budget(hair::estimate_generation(doc, *head, whole),
                                  whole.memory_budget_bytes);
        const auto start = std::chrono::steady_clock::now();
        strands = StrandCache::generateAll(doc, *head, fraction, progress, memoryBudget);
        ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                 .count();
    }
    catch (const hair::GenerationCancelled&)
    {
        throw;
    }
    catch (const hair::HairError& e)
    {
        // These messages name the field, not the files: say which style and head they concern.
        throw hair::DocumentException(stylePath + " on head " + headFile + ": " + e.what());
    }
    LoadedStyle loaded{std::move(head), std::move(doc), std::move(strands), path, ms};
    loaded.headChanged = headChanged;
    return loaded;
}

void StyleSession::adoptRecovered(LoadedStyle loaded, const QString& originalPath)
{
    loaded.path = originalPath;
    adoptStyle(std::move(loaded));
    undo_.resetClean(); // no state of the history is the saved file
}

void StyleSession::adoptStyle(LoadedStyle loaded)
{
    if (!loaded.head)
        throw hair::InvalidInputException("a loaded style needs a head");
    const bool changed = loaded.headChanged;
    reset_(std::move(loaded.head), std::move(loaded.doc), std::move(loaded.strands), loaded.path,
           loaded.generationMs);
    if (changed)
        undo_.resetClean(); // the head reference differs from the file: save to keep it
}

void StyleSession::saveStyle(const QString& path)
{
    const fs::path file = toStd(path);
    hair::StyleDocument doc = doc_;
    if (head_)
        doc.head.path = hair::head_path_to_save(file, doc.head.path, head_->source_path());
    // The name follows the file until the user gives one: a new style's "untitled", or the base
    // name of the file it was saved as or opened from before.
    if (doc.name == kUntitledName ||
        (!filePath_.isEmpty() && doc.name == toStd(QFileInfo(filePath_).completeBaseName())))
        doc.name = toStd(QFileInfo(path).completeBaseName());
    hair::save_style(doc, file.string());
    doc_.head.path = doc.head.path;
    doc_.name = doc.name;
    undo_.setClean();
    if (filePath_ != path)
    {
        filePath_ = path;
        emit filePathChanged(filePath_);
    }
}

void StyleSession::importHead(const QString& path, const hair::LengthUnit& units)
{
    newStyle(std::make_shared<hair::Head>(hair::Head::load(toStd(path), units)));
}
