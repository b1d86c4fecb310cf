#pragma once
// A forward-only XML cursor over libxml2's xmlTextReader, for readers of
// large GML files (GSI Fundamental Geospatial Data, PLATEAU CityGML): one
// node at a time, constant memory, and every problem one line
// "FILE: line N: problem" (an InputError).
//
// Encodings: whatever the XML declaration names (libxml2 converts to UTF-8
// with iconv); a declared Shift_JIS is read as its superset CP932 (Windows
// code page of the Japanese files, with NEC/IBM extensions glibc's SHIFT_JIS
// refuses); a file without a declared encoding that is not valid UTF-8 is
// read as CP932 (the GSI data before 2016-10-31 is Shift_JIS).
// No network access, no entity expansion.
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

namespace cmd {

class XmlStream {
public:
    enum class Kind { Start, End, Text };

    static XmlStream open_file(const std::filesystem::path& file);
    // `name` appears in messages in place of a file name.
    static XmlStream open_memory(std::string_view bytes, const std::string& name);
    XmlStream(XmlStream&&) noexcept;
    XmlStream& operator=(XmlStream&&) noexcept;
    ~XmlStream();

    // Advances to the next start tag, end tag or text (comments, processing
    // instructions and whitespace-only text are skipped). An empty element
    // <a/> gives a Start and then an End. False at the end of the document;
    // an XML error throws InputError.
    bool next();
    Kind kind() const;
    std::string_view local_name() const;  // of the element (Start, End)
    std::string_view ns() const;          // its namespace URI, "" when none
    int depth() const;                    // the root element is at depth 0
    // Attribute by local name (any namespace, first match); "" when absent.
    std::string attribute(std::string_view local) const;
    std::string_view text() const;        // Text: the characters, UTF-8
    int line() const;                     // line of the current element (1-based); for text, about
    // The encoding the bytes were read in ("" = UTF-8 as declared or implied).
    const std::string& encoding() const;
    const std::string& name() const;
    // Throws InputError "NAME: line N: problem".
    [[noreturn]] void fail(const std::string& problem) const;
    [[noreturn]] void fail_at(int line, const std::string& problem) const;

private:
    struct Impl;
    explicit XmlStream(std::unique_ptr<Impl>);
    std::unique_ptr<Impl> impl_;
};

// Runs the whole document through `h`: h.start() at each start tag, h.end()
// at each end tag (the stream is on the element), h.characters(text) for each
// text. False when the document has no element.
template <class Handler>
bool stream_document(XmlStream& x, Handler& h) {
    bool any = false;
    while (x.next()) {
        any = true;
        switch (x.kind()) {
            case XmlStream::Kind::Start: h.start(); break;
            case XmlStream::Kind::End: h.end(); break;
            case XmlStream::Kind::Text: h.characters(x.text()); break;
        }
    }
    return any;
}

}  // namespace cmd
