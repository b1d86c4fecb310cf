#include "cmdhub/xml_stream.hpp"

#include <libxml/xmlreader.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <functional>
#include <vector>

#include "cmdhub/error.hpp"

namespace cmd {
namespace {

void quiet_generic(void*, const char*, ...) {}

std::string lower(std::string s) {
    for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

// The encoding named in the XML declaration at the start of `head`, "" if none.
std::string declared_encoding(std::string_view head) {
    if (head.substr(0, 3) == "\xEF\xBB\xBF") head.remove_prefix(3);
    if (head.substr(0, 5) != "<?xml") return {};
    const auto end = head.find("?>");
    const std::string decl(head.substr(0, end == std::string_view::npos ? head.size() : end));
    const auto k = decl.find("encoding");
    if (k == std::string::npos) return {};
    const auto q = decl.find_first_of("\"'", k);
    if (q == std::string::npos) return {};
    const auto q2 = decl.find(decl[q], q + 1);
    if (q2 == std::string::npos) return {};
    return decl.substr(q + 1, q2 - q - 1);
}

// Strict UTF-8 check (RFC 3629), carried across chunk borders by `pending`.
struct Utf8Check {
    int pending = 0;
    bool ok = true;
    void feed(const unsigned char* p, std::size_t n) {
        for (std::size_t i = 0; i < n && ok; ++i) {
            const unsigned char c = p[i];
            if (pending > 0) {
                if ((c & 0xC0) != 0x80) ok = false;
                --pending;
            } else if (c < 0x80) {
            } else if (c >= 0xC2 && c <= 0xDF) {
                pending = 1;
            } else if (c >= 0xE0 && c <= 0xEF) {
                pending = 2;
            } else if (c >= 0xF0 && c <= 0xF4) {
                pending = 3;
            } else {
                ok = false;
            }
        }
    }
};

// The encoding to force on libxml2: CP932 for declared Shift_JIS (its
// superset) or for undeclared bytes that are not UTF-8; else "" (as declared).
std::string forced_encoding(std::string_view head, const std::function<bool()>& all_utf8) {
    const std::string d = lower(declared_encoding(head));
    if (d == "shift_jis" || d == "shift-jis" || d == "sjis" || d == "x-sjis" || d == "ms_kanji" || d == "windows-31j")
        return "CP932";
    if (d.empty() && !all_utf8()) return "CP932";
    return {};
}

constexpr int kOptions = XML_PARSE_NONET | XML_PARSE_HUGE | XML_PARSE_NOCDATA | XML_PARSE_COMPACT | XML_PARSE_BIG_LINES;

}  // namespace

struct XmlStream::Impl {
    xmlTextReaderPtr reader = nullptr;
    std::string name, encoding, bytes;  // bytes: the memory input, kept alive
    std::string error;
    int error_line = 0;
    bool pending_end = false;  // an empty element's synthesized End is next
    std::vector<std::string_view> open;  // qualified names of the open elements (libxml2's dictionary strings)
    long long size = -1;                 // bytes of the input
    Kind kind = Kind::Start;
    ~Impl() {
        if (reader) xmlFreeTextReader(reader);
    }
    static void on_error(void* arg, xmlErrorPtr e) {
        auto* self = static_cast<Impl*>(arg);
        if (!e || e->level < XML_ERR_ERROR || !self->error.empty()) return;
        std::string m = e->message ? e->message : "unknown XML error";
        while (!m.empty() && (m.back() == '\n' || m.back() == '\r' || m.back() == ' ')) m.pop_back();
        std::replace(m.begin(), m.end(), '\n', ' ');
        self->error = m;
        self->error_line = e->line;
    }
    void attach() {
        if (!reader) throw InputError(name + ": cannot open as XML");
        xmlTextReaderSetStructuredErrorHandler(reader, &Impl::on_error, this);
    }
};

XmlStream::XmlStream(std::unique_ptr<Impl> p) : impl_(std::move(p)) {}
XmlStream::XmlStream(XmlStream&&) noexcept = default;
XmlStream& XmlStream::operator=(XmlStream&&) noexcept = default;
XmlStream::~XmlStream() = default;

XmlStream XmlStream::open_file(const std::filesystem::path& file) {
    xmlSetGenericErrorFunc(nullptr, quiet_generic);
    auto impl = std::make_unique<Impl>();
    impl->name = file.string();
    std::ifstream in(file, std::ios::binary);
    if (!in) throw InputError(impl->name + ": cannot open");
    char head[1024];
    in.read(head, sizeof head);
    const std::string_view h(head, static_cast<std::size_t>(in.gcount()));
    if (h.empty()) throw InputError(impl->name + ": empty file");
    impl->encoding = forced_encoding(h, [&] {
        Utf8Check u;
        std::ifstream all(file, std::ios::binary);
        std::vector<char> buf(1 << 16);
        while (all && u.ok) {
            all.read(buf.data(), static_cast<std::streamsize>(buf.size()));
            u.feed(reinterpret_cast<const unsigned char*>(buf.data()), static_cast<std::size_t>(all.gcount()));
        }
        return u.ok && u.pending == 0;
    });
    std::error_code ec;
    const auto bytes = std::filesystem::file_size(file, ec);
    if (!ec) impl->size = static_cast<long long>(bytes);
    impl->reader = xmlReaderForFile(impl->name.c_str(), impl->encoding.empty() ? nullptr : impl->encoding.c_str(),
                                    kOptions);
    impl->attach();
    return XmlStream(std::move(impl));
}

XmlStream XmlStream::open_memory(std::string_view bytes, const std::string& name) {
    xmlSetGenericErrorFunc(nullptr, quiet_generic);
    auto impl = std::make_unique<Impl>();
    impl->name = name;
    if (bytes.empty()) throw InputError(name + ": empty file");
    impl->bytes.assign(bytes);
    impl->encoding = forced_encoding(bytes.substr(0, 1024), [&] {
        Utf8Check u;
        u.feed(reinterpret_cast<const unsigned char*>(impl->bytes.data()), impl->bytes.size());
        return u.ok && u.pending == 0;
    });
    if (impl->bytes.size() > static_cast<std::size_t>(INT32_MAX)) throw InputError(name + ": too large");
    impl->size = static_cast<long long>(impl->bytes.size());
    impl->reader = xmlReaderForMemory(impl->bytes.data(), static_cast<int>(impl->bytes.size()), nullptr,
                                      impl->encoding.empty() ? nullptr : impl->encoding.c_str(), kOptions);
    impl->attach();
    return XmlStream(std::move(impl));
}

bool XmlStream::next() {
    Impl& m = *impl_;
    if (m.pending_end) {
        m.pending_end = false;
        m.kind = Kind::End;
        return true;
    }
    for (;;) {
        const int r = xmlTextReaderRead(m.reader);
        if (r < 0 || !m.error.empty()) {
            std::string msg = m.error.empty() ? std::string("malformed XML") : m.error;
            // libxml2's streaming reader calls a truncated file "extra content":
            // say where it ends instead.
            if (!m.open.empty() && m.size >= 0 && xmlTextReaderByteConsumed(m.reader) >= m.size)
                msg += " (the file ends inside <" + std::string(m.open.back()) + ">: truncated?)";
            const int line = m.error_line > 0 ? m.error_line : xmlTextReaderGetParserLineNumber(m.reader);
            throw InputError(m.name + ": line " + std::to_string(line) + ": XML error: " + msg +
                             (m.encoding.empty() ? "" : " (read as " + m.encoding + ")"));
        }
        if (r == 0) return false;
        switch (xmlTextReaderNodeType(m.reader)) {
            case XML_READER_TYPE_ELEMENT:
                m.kind = Kind::Start;
                m.pending_end = xmlTextReaderIsEmptyElement(m.reader) == 1;
                if (!m.pending_end) {
                    const xmlChar* q = xmlTextReaderConstName(m.reader);
                    m.open.emplace_back(q ? reinterpret_cast<const char*>(q) : "");
                }
                return true;
            case XML_READER_TYPE_END_ELEMENT:
                m.kind = Kind::End;
                if (!m.open.empty()) m.open.pop_back();
                return true;
            case XML_READER_TYPE_TEXT:
            case XML_READER_TYPE_CDATA:
                m.kind = Kind::Text;
                return true;
            default:
                break;  // whitespace, comments, PIs, doctype
        }
    }
}

XmlStream::Kind XmlStream::kind() const { return impl_->kind; }

std::string_view XmlStream::local_name() const {
    const xmlChar* n = xmlTextReaderConstLocalName(impl_->reader);
    return n ? std::string_view(reinterpret_cast<const char*>(n)) : std::string_view();
}

std::string_view XmlStream::ns() const {
    const xmlChar* n = xmlTextReaderConstNamespaceUri(impl_->reader);
    return n ? std::string_view(reinterpret_cast<const char*>(n)) : std::string_view();
}

int XmlStream::depth() const { return xmlTextReaderDepth(impl_->reader); }

std::string XmlStream::attribute(std::string_view local) const {
    xmlTextReaderPtr r = impl_->reader;
    if (impl_->kind != Kind::Start || xmlTextReaderHasAttributes(r) != 1) return {};
    std::string out;
    if (xmlTextReaderMoveToFirstAttribute(r) == 1) {
        do {
            const xmlChar* n = xmlTextReaderConstLocalName(r);
            if (n && local == reinterpret_cast<const char*>(n)) {
                const xmlChar* v = xmlTextReaderConstValue(r);
                out = v ? reinterpret_cast<const char*>(v) : "";
                break;
            }
        } while (xmlTextReaderMoveToNextAttribute(r) == 1);
        xmlTextReaderMoveToElement(r);
    }
    return out;
}

std::string_view XmlStream::text() const {
    const xmlChar* v = xmlTextReaderConstValue(impl_->reader);
    return v ? std::string_view(reinterpret_cast<const char*>(v)) : std::string_view();
}

int XmlStream::line() const {
    // The node's own line (the parser reads ahead); for a long text node
    // libxml2 records where its last chunk began, so take the parser's then.
    xmlNodePtr n = xmlTextReaderCurrentNode(impl_->reader);
    if (n && impl_->kind != Kind::Text) {
        const long l = xmlGetLineNo(n);
        if (l > 0) return static_cast<int>(l);
    }
    return xmlTextReaderGetParserLineNumber(impl_->reader);
}
const std::string& XmlStream::encoding() const { return impl_->encoding; }
const std::string& XmlStream::name() const { return impl_->name; }

void XmlStream::fail(const std::string& problem) const { fail_at(line(), problem); }
void XmlStream::fail_at(int line, const std::string& problem) const {
    throw InputError(impl_->name + ": line " + std::to_string(line) + ": " + problem);
}

}  // namespace cmd
