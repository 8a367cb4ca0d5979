//! Markdown (the format of the report files) as plain text for the terminal: headings
//! underlined, tables as aligned columns, emphasis and code marks dropped, links written as
//! `text (address)`. The files keep their markdown; only what is printed is converted.

/// A report section for the terminal: its title underlined, its body, a blank line.
pub fn section(title: &str, markdown: &str) -> String {
    format!(
        "{}\n{}\n\n{}\n\n",
        inline(title),
        "=".repeat(inline(title).chars().count()),
        to_plain(markdown).trim_end()
    )
}

/// `markdown` as plain text.
pub fn to_plain(markdown: &str) -> String {
    let mut out = String::new();
    let mut table: Vec<Vec<String>> = Vec::new();
    for line in markdown.lines() {
        let t = line.trim();
        if t.starts_with('|') {
            if !is_separator_row(t) {
                table.push(cells(t));
            }
            continue;
        }
        if !table.is_empty() {
            out.push_str(&render_table(&table));
            table.clear();
        }
        out.push_str(&plain_line(line));
        out.push('\n');
    }
    if !table.is_empty() {
        out.push_str(&render_table(&table));
    }
    out
}

/// One line outside a table: a heading underlined, any other line with its inline marks dropped.
fn plain_line(line: &str) -> String {
    let hashes = line.chars().take_while(|&c| c == '#').count();
    if hashes > 0 && line[hashes..].starts_with(' ') {
        let text = inline(line[hashes..].trim());
        let mark = if hashes == 1 { "=" } else { "-" };
        return format!("{text}\n{}", mark.repeat(text.chars().count()));
    }
    inline(line)
}

/// Whether a table row is the `|---|:--:|` line under the header.
fn is_separator_row(row: &str) -> bool {
    row.chars().all(|c| matches!(c, '|' | '-' | ':' | ' '))
}

/// The cells of a table row, inline marks dropped.
fn cells(row: &str) -> Vec<String> {
    let inner = row.trim().trim_start_matches('|').trim_end_matches('|');
    inner.split('|').map(|c| inline(c.trim())).collect()
}

/// Rows as columns padded to their widest cell, the header underlined with dashes.
fn render_table(rows: &[Vec<String>]) -> String {
    let columns = rows.iter().map(Vec::len).max().unwrap_or(0);
    let width = |k: usize| {
        rows.iter()
            .filter_map(|r| r.get(k))
            .map(|c| c.chars().count())
            .max()
            .unwrap_or(0)
    };
    let widths: Vec<usize> = (0..columns).map(width).collect();
    let line = |row: &[String]| {
        let padded: Vec<String> = (0..columns)
            .map(|k| {
                let cell = row.get(k).map_or("", String::as_str);
                format!("{cell:<w$}", w = widths[k])
            })
            .collect();
        format!("{}\n", padded.join("  ").trim_end())
    };
    let mut s = line(&rows[0]);
    let rule: Vec<String> = widths.iter().map(|&w| "-".repeat(w)).collect();
    s.push_str(&format!("{}\n", rule.join("  ")));
    for row in &rows[1..] {
        s.push_str(&line(row));
    }
    s
}

/// Drops `**` and backticks and writes `[text](address)` as `text (address)`.
fn inline(text: &str) -> String {
    let text = text.replace("**", "").replace('`', "");
    let mut out = String::with_capacity(text.len());
    let mut rest = text.as_str();
    while let Some(open) = rest.find('[') {
        let after = &rest[open + 1..];
        let link = after.find("](").and_then(|close| {
            let target = &after[close + 2..];
            target
                .find(')')
                .map(|end| (&after[..close], &target[..end], &target[end + 1..]))
        });
        match link {
            Some((label, address, tail)) if !label.contains('[') => {
                out.push_str(&rest[..open]);
                out.push_str(&format!("{label} ({address})"));
                rest = tail;
            }
            _ => {
                out.push_str(&rest[..=open]);
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_headings_and_marks_become_plain_text() {
        let md = "## Table 9\n\nThe **angle** is `53°`, see [repose](docs/repose.md).\n\n\
                  | run | angle (°) |\n|---|---:|\n| pb01 | 38.2 |\n| table9 | 53 |\n";
        let plain = to_plain(md);
        assert_eq!(
            plain,
            "Table 9\n-------\n\nThe angle is 53°, see repose (docs/repose.md).\n\n\
             run     angle (°)\n------  ---------\npb01    38.2\ntable9  53\n"
        );
        assert!(!plain.contains('|') && !plain.contains("##"));
    }
}
