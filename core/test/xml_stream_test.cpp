// cmd::XmlStream: events, encodings, and one-line errors.
#include <gtest/gtest.h>

#include <fstream>

#include "cmdhub/error.hpp"
#include "cmdhub/xml_stream.hpp"
#include "test_util.hpp"

using namespace cmd;

namespace {
std::string events(XmlStream x) {
    std::string s;
    while (x.next()) {
        if (x.kind() == XmlStream::Kind::Start) s += "<" + std::string(x.local_name()) + ">";
        else if (x.kind() == XmlStream::Kind::End) s += "</" + std::string(x.local_name()) + ">";
        else s += std::string(x.text());
    }
    return s;
}
std::string error_of(const std::string& bytes) {
    try {
        events(XmlStream::open_memory(bytes, "bad.xml"));
    } catch (const InputError& e) {
        return e.what();
    }
    return {};
}
}  // namespace

TEST(XmlStream, EventsNamespacesAttributesAndEmptyElements) {
    auto x = XmlStream::open_memory(
        "<?xml version=\"1.0\"?>\n<a xmlns=\"urn:A\" xmlns:g=\"urn:G\"><g:b g:id=\"7\" n=\"x\"/>t<!-- c --><c>1 2</c></a>",
        "m.xml");
    ASSERT_TRUE(x.next());
    EXPECT_EQ(x.local_name(), "a");
    EXPECT_EQ(x.ns(), "urn:A");
    EXPECT_EQ(x.depth(), 0);
    ASSERT_TRUE(x.next());
    EXPECT_EQ(x.local_name(), "b");
    EXPECT_EQ(x.ns(), "urn:G");
    EXPECT_EQ(x.attribute("id"), "7");
    EXPECT_EQ(x.attribute("n"), "x");
    EXPECT_EQ(x.attribute("none"), "");
    ASSERT_TRUE(x.next());
    EXPECT_EQ(x.kind(), XmlStream::Kind::End);  // the empty element's end
    EXPECT_EQ(x.local_name(), "b");
    EXPECT_EQ(events(XmlStream::open_memory("<a><b/>t<c>1 2</c></a>", "m")), "<a><b></b>t<c>1 2</c></a>");
}

TEST(XmlStream, ShiftJisDeclaredOrNotIsReadAsUtf8) {
    // 地表面 in Shift_JIS: 0x92 0x6E 0x95 0x5C 0x96 0xCA.
    const std::string sjis = "\x92\x6E\x95\x5C\x96\xCA";
    const std::string utf8 = "\xE5\x9C\xB0\xE8\xA1\xA8\xE9\x9D\xA2";
    auto a = XmlStream::open_memory("<?xml version=\"1.0\" encoding=\"Shift_JIS\"?><t>" + sjis + "</t>", "a");
    EXPECT_EQ(a.encoding(), "CP932");
    EXPECT_EQ(events(std::move(a)), "<t>" + utf8 + "</t>");
    auto b = XmlStream::open_memory("<?xml version=\"1.0\"?><t>" + sjis + "</t>", "b");  // undeclared, not UTF-8
    EXPECT_EQ(b.encoding(), "CP932");
    EXPECT_EQ(events(std::move(b)), "<t>" + utf8 + "</t>");
    auto c = XmlStream::open_memory("\xEF\xBB\xBF<?xml version=\"1.0\"?><t>" + utf8 + "</t>", "c");  // BOM
    EXPECT_EQ(c.encoding(), "");
    EXPECT_EQ(events(std::move(c)), "<t>" + utf8 + "</t>");
    // CR LF line ends arrive as LF (XML 1.0 section 2.11).
    EXPECT_EQ(events(XmlStream::open_memory("<t>a\r\nb</t>", "d")), "<t>a\nb</t>");
}

TEST(XmlStream, MalformedInputIsOneLineWithTheLine) {
    for (const char* bad : {"<a>\n<b>\n</a>", "<a>\n<b>text", "<a x=1></a>", "\x01\x02", "<a></a><b/>"}) {
        const std::string m = error_of(bad);
        ASSERT_FALSE(m.empty()) << bad;
        EXPECT_EQ(m.find('\n'), std::string::npos) << m;
        EXPECT_EQ(m.rfind("bad.xml: line ", 0), 0u) << m;
        EXPECT_NE(m.find("XML error"), std::string::npos) << m;
    }
    EXPECT_NE(error_of("<a>\n<b>\n</a>").find("line 3"), std::string::npos) << error_of("<a>\n<b>\n</a>");
    // A file cut short says where it ends.
    const std::string cut = error_of("<?xml version=\"1.0\"?>\n<a>\n<g:b xmlns:g=\"urn:g\">1 2 3\n4 5");
    EXPECT_NE(cut.find("(the file ends inside <g:b>: truncated?)"), std::string::npos) << cut;
    TempDir t;
    EXPECT_THROW(XmlStream::open_file(t / "missing.xml"), InputError);
    std::ofstream(t / "empty.xml").close();
    EXPECT_THROW(XmlStream::open_file(t / "empty.xml"), InputError);
}

TEST(XmlStream, NoExternalEntitiesLoaded) {
    TempDir t;
    std::ofstream(t / "secret.txt") << "SECRET";
    const std::string doc = "<?xml version=\"1.0\"?><!DOCTYPE a [<!ENTITY e SYSTEM \"" + (t / "secret.txt").string() +
                            "\">]><a>&e;</a>";
    std::string s;
    try {
        s = events(XmlStream::open_memory(doc, "xxe.xml"));
    } catch (const InputError&) {
    }
    EXPECT_EQ(s.find("SECRET"), std::string::npos) << s;
}
