// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Private to the tools layer: reading YAML with errors that name the file, the line and the allowed range (the
// scenario loader, Scenario.cpp).
#ifndef OMPL_REPLAN_TOOLS_YAML_READER_
#define OMPL_REPLAN_TOOLS_YAML_READER_

#include "ompl_replan/Exception.h"

#include <Eigen/Core>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace ompl_replan::tools
{
inline std::string str(double v)
{
    std::ostringstream os;
    os << v;
    return os.str();
}

/** The interval a number must lie in, and its unit, as the errors state it ("in (0, 1000] m"); optionally also 0 or
    any negative number, a documented special value ("0 (no limit) or in [0.0001, 100]"). */
struct Range
{
    enum class Also
    {
        NOTHING,
        ZERO,
        NEGATIVE
    };

    double lower;
    double upper;
    bool lowerOpen;
    bool upperOpen;
    std::string unit;
    Also also{Also::NOTHING};
    /** What the special value means. */
    std::string meaning{};

    bool contains(double v) const
    {
        if (!std::isfinite(v))
            return false;
        if ((also == Also::ZERO && v == 0.0) || (also == Also::NEGATIVE && v < 0.0))
            return true;
        return (lowerOpen ? v > lower : v >= lower) && (upperOpen ? v < upper : v <= upper);
    }
    std::string text() const
    {
        const std::string special = also == Also::ZERO ? "0" : also == Also::NEGATIVE ? "negative" : "";
        return (special.empty() ? "" : special + " (" + meaning + ") or ") + "in " + (lowerOpen ? "(" : "[") +
               str(lower) + ", " + str(upper) + (upperOpen ? ")" : "]") + (unit.empty() ? "" : " " + unit);
    }
};

/** [lower, upper] */
inline Range closed(double lower, double upper, const std::string &unit = "")
{
    return {lower, upper, false, false, unit};
}

/** (0, upper] */
inline Range positive(double upper, const std::string &unit = "")
{
    return {0.0, upper, true, false, unit};
}

/** \e range, or 0 meaning \e meaning. */
inline Range orZero(Range range, const std::string &meaning)
{
    range.also = Range::Also::ZERO;
    range.meaning = meaning;
    return range;
}

/** \e range, or any negative number meaning \e meaning. */
inline Range orNegative(Range range, const std::string &meaning)
{
    range.also = Range::Also::NEGATIVE;
    range.meaning = meaning;
    return range;
}

/** Reads YAML nodes with errors that name the file and the line. */
class YamlReader
{
public:
    explicit YamlReader(std::string file) : file_(std::move(file))
    {
    }

    [[noreturn]] void fail(const YAML::Node &node, const std::string &what) const
    {
        std::ostringstream os;
        os << file_;
        if (node && node.Mark().line >= 0)
            os << ":" << node.Mark().line + 1;
        os << ": " << what;
        throw Exception(os.str());
    }

    /** Checks that \e map is a map and gives no key twice (yaml-cpp would keep the first silently). */
    void uniqueKeys(const YAML::Node &map, const std::string &context) const
    {
        if (!map.IsMap())
            fail(map, context + " must be a map");
        std::map<std::string, int> lines;
        for (const auto &item : map)
        {
            // YAML allows any node as a key ("? [a, b]: 1"), yaml-cpp's conversion to a name fails on them.
            if (!item.first.IsScalar())
                fail(item.first, "a key of " + context + " must be a name (got " +
                                     (item.first.IsSequence() ? "a list"
                                      : item.first.IsMap()    ? "a map"
                                                              : "nothing") +
                                     ")");
            const auto key = item.first.Scalar();
            const int line = item.first.Mark().line + 1;
            const auto [first, inserted] = lines.emplace(key, line);
            if (!inserted)
                fail(item.first, "'" + key + "' is given twice in " + context +
                                     (first->second == line ? " (both on line " + std::to_string(line) + ")"
                                                            : " (lines " + std::to_string(first->second) + " and " +
                                                                  std::to_string(line) + ")"));
        }
    }

    void keys(const YAML::Node &map, const std::set<std::string> &allowed, const std::string &context) const
    {
        uniqueKeys(map, context);
        for (const auto &item : map)
        {
            const auto key = item.first.Scalar();
            if (!allowed.count(key))
            {
                std::string list;
                for (const auto &a : allowed)
                    list += (list.empty() ? "" : ", ") + a;
                fail(item.first, "unknown key '" + key + "' in " + context + " (expected one of: " + list + ")");
            }
        }
    }

    /** \e node, which must be a list; \e what names it in the error. */
    YAML::Node sequence(const YAML::Node &node, const std::string &what) const
    {
        if (!node.IsSequence())
            fail(node, what + " must be a list");
        return node;
    }

    YAML::Node required(const YAML::Node &map, const std::string &key, const std::string &context) const
    {
        if (!map.IsMap())  // yaml-cpp's operator[] throws on a scalar ("operator[] call on a scalar")
            fail(map, context + " must be a map");
        const YAML::Node node = map[key];
        if (!node)
            fail(map, context + " needs '" + key + "'");
        return node;
    }

    double number(const YAML::Node &node, const std::string &what) const
    {
        if (!node.IsScalar())
            fail(node, what + " must be a number");
        try
        {
            const double v = node.as<double>();
            if (!std::isfinite(v))
                fail(node, what + " must be finite");
            return v;
        }
        catch (const YAML::BadConversion &)
        {
            fail(node, what + " must be a number (got '" + node.Scalar() + "')");
        }
    }

    /** A number in \e range; anything else (also NaN and infinities) is an error stating the range. */
    double number(const YAML::Node &node, const std::string &what, const Range &range) const
    {
        if (!node.IsScalar())
            fail(node, what + " must be a number " + range.text());
        double v = 0.0;
        try
        {
            v = node.as<double>();
        }
        catch (const YAML::BadConversion &)
        {
            fail(node, what + " must be a number " + range.text() + " (got '" + node.Scalar() + "')");
        }
        if (!range.contains(v))
            fail(node, what + " must be " + range.text() + " (got " + node.Scalar() + ")");
        return v;
    }

    double number(const YAML::Node &map, const std::string &key, double fallback, const Range &range) const
    {
        return map[key] ? number(map[key], "'" + key + "'", range) : fallback;
    }

    /** A decimal integer in [\e lower, \e upper], read as an integer: "1e18", "2.5", "0x10" or a value out of the
        range (also one beyond 64 bits) is an error stating the range, never a float cast or a wrap-around. */
    std::uint64_t integer(const YAML::Node &node, const std::string &what, std::uint64_t lower,
                          std::uint64_t upper) const
    {
        const std::string expected =
            what + " must be an integer in [" + std::to_string(lower) + ", " + std::to_string(upper) + "]";
        if (!node.IsScalar())
            fail(node, expected);
        const std::string &text = node.Scalar();
        const char *begin = text.c_str() + (!text.empty() && text[0] == '+' ? 1 : 0);
        const char *end = text.c_str() + text.size();
        std::uint64_t v = 0;
        const auto [stop, error] = std::from_chars(begin, end, v);
        if (begin == end || error != std::errc() || stop != end || v < lower || v > upper)
            fail(node, expected + " (got " + text + ")");
        return v;
    }

    bool boolean(const YAML::Node &node, const std::string &what) const
    {
        try
        {
            return node.as<bool>();
        }
        catch (const YAML::BadConversion &)
        {
            fail(node, what + " must be true or false");
        }
    }

    std::string text(const YAML::Node &node, const std::string &what) const
    {
        if (!node.IsScalar())
            fail(node, what + " must be a string");
        return node.Scalar();
    }

    std::vector<double> numbers(const YAML::Node &node, const std::string &what, std::size_t size = 0) const
    {
        if (!node.IsSequence())
            fail(node, what + " must be a list of numbers");
        std::vector<double> values;
        for (const auto &v : node)
            values.push_back(number(v, what));
        if (size > 0 && values.size() != size)
            fail(node,
                 what + " must have " + std::to_string(size) + " values (got " + std::to_string(values.size()) + ")");
        return values;
    }

    /** A list of numbers, each in \e range; \e size > 0: exactly that many. */
    std::vector<double> numbers(const YAML::Node &node, const std::string &what, const Range &range,
                                std::size_t size = 0) const
    {
        if (!node.IsSequence())
            fail(node, what + " must be a list of numbers " + range.text());
        if (size > 0 && node.size() != size)
            fail(node,
                 what + " must have " + std::to_string(size) + " values (got " + std::to_string(node.size()) + ")");
        std::vector<double> values;
        for (const auto &v : node)
            values.push_back(number(v, what, range));
        return values;
    }

    Eigen::Vector3d vector3(const YAML::Node &node, const std::string &what, const Range &range) const
    {
        const auto v = numbers(node, what, range, 3);
        return {v[0], v[1], v[2]};
    }

    const std::string &file() const
    {
        return file_;
    }

private:
    std::string file_;
};

/** Counts YAML documents, and notes where the second one's first node is. */
struct DocumentCounter : YAML::EventHandler
{
    int documents{0};
    /** 1-based line of the second document's first node (of its start when it has none), 0 before. */
    int line{0};

    void OnDocumentStart(const YAML::Mark &mark) override
    {
        if (++documents == 2)
            line = mark.line + 1;
        firstNode = documents == 2;
    }
    void OnDocumentEnd() override {}
    void OnNull(const YAML::Mark &mark, YAML::anchor_t) override
    {
        node(mark);
    }
    void OnAlias(const YAML::Mark &mark, YAML::anchor_t) override
    {
        node(mark);
    }
    void OnScalar(const YAML::Mark &mark, const std::string &, YAML::anchor_t, const std::string &) override
    {
        node(mark);
    }
    void OnSequenceStart(const YAML::Mark &mark, const std::string &, YAML::anchor_t, YAML::EmitterStyle::value) override
    {
        node(mark);
    }
    void OnSequenceEnd() override {}
    void OnMapStart(const YAML::Mark &mark, const std::string &, YAML::anchor_t, YAML::EmitterStyle::value) override
    {
        node(mark);
    }
    void OnMapEnd() override {}

private:
    void node(const YAML::Mark &mark)
    {
        if (firstNode)
            line = mark.line + 1;
        firstNode = false;
    }
    bool firstNode{false};
};

/** The line of the second YAML document of \e file, if it has one (yaml-cpp's LoadFile() reads the first and drops
    the others). The parser is asked for two documents at most: on some malformed input yaml-cpp 0.7 hands out empty
    documents for ever, and LoadAllFromFile() then fills the memory. */
inline std::optional<int> secondDocumentLine(const std::string &file)
{
    std::ifstream in(file);
    YAML::Parser parser(in);
    DocumentCounter counter;
    if (!parser.HandleNextDocument(counter) || !parser.HandleNextDocument(counter))
        return std::nullopt;
    return counter.line;
}
}  // namespace ompl_replan::tools

#endif
