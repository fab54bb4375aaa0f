#include <gvgmap/mapping/warningLog.h>

#include <cctype>

namespace gvgmap::mapping
{
std::string TWarningLog::kindOf(const std::string& text)
{
	std::string k;
	const auto digit = [&](size_t i)
	{
		return i < text.size() &&
		       std::isdigit(static_cast<unsigned char>(text[i]));
	};
	for (size_t i = 0; i < text.size(); i++)
	{
		if (!digit(i))
		{
			k += text[i];
			continue;
		}
		while (digit(i) || (text[i] == '.' && digit(i + 1)))
			i++;
		k += '#';
		i--;
	}
	return k;
}

void TWarningLog::add(const std::string& warning)
{
	m_count++;
	auto [it, isNew] = m_kinds.try_emplace(kindOf(warning));
	TKind& kind = it->second;
	if (isNew)
	{
		kind.first = warning;
		m_kindOrder.push_back(it->first);
	}
	if (++kind.seen <= kMaxPerKind && m_kept.size() < kMaxLines)
		m_kept.push_back(warning);
}

std::vector<std::string> TWarningLog::lines() const
{
	std::vector<std::string> out = m_kept;
	size_t summaries = 0;
	for (const auto& k : m_kindOrder)
	{
		const TKind& kind = m_kinds.at(k);
		if (kind.seen > kMaxPerKind && summaries++ < kMaxSummaries)
			out.push_back(
			    std::to_string(kind.seen - kMaxPerKind) +
			    " more warnings like: " + kind.first);
	}
	return out;
}

}  // namespace gvgmap::mapping
