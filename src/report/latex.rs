//! Text for LaTeX and Markdown tables: escaping every special character, and writing one
//! neutral [`Grid`] as a booktabs `tabular` or a GitHub Markdown table.
//!
//! The LaTeX needs only `booktabs` and compiles with `pdflatex` in its default (OT1 or T1,
//! UTF-8 input) setup: the ten specials `\ { } _ & % # $ ~ ^` and `< > |` are escaped, the
//! typographic characters planfig's numbers use (−, ×, µ, en dash, no-break space, ...) and
//! Latin-1 accented letters become LaTeX commands, and anything else outside ASCII becomes
//! `?` (pdflatex cannot set it without more packages).

/// `s` escaped for LaTeX text mode.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        match c {
            '\\' => out.push_str("\\textbackslash{}"),
            '{' => out.push_str("\\{"),
            '}' => out.push_str("\\}"),
            '_' => out.push_str("\\_"),
            '&' => out.push_str("\\&"),
            '%' => out.push_str("\\%"),
            '#' => out.push_str("\\#"),
            '$' => out.push_str("\\$"),
            '~' => out.push_str("\\textasciitilde{}"),
            '^' => out.push_str("\\textasciicircum{}"),
            '<' => out.push_str("\\textless{}"),
            '>' => out.push_str("\\textgreater{}"),
            '|' => out.push_str("\\textbar{}"),
            // A line break or tab inside a cell would end the row or do nothing useful.
            c if c.is_control() => out.push(' '),
            c if c.is_ascii() => out.push(c),
            c => out.push_str(&unicode(c)),
        }
    }
    out
}

/// A non-ASCII character as LaTeX that pdflatex sets without extra packages.
fn unicode(c: char) -> String {
    let s = match c {
        '\u{2212}' => "$-$",
        '\u{00a0}' => "~",
        '\u{202f}' | '\u{2009}' => "\\,",
        '\u{00b5}' | '\u{03bc}' => "$\\mu$",
        '\u{00d7}' => "$\\times$",
        '\u{00b1}' => "$\\pm$",
        '\u{2264}' => "$\\leq$",
        '\u{2265}' => "$\\geq$",
        '\u{2248}' => "$\\approx$",
        '\u{00b0}' => "$^\\circ$",
        '\u{00b2}' => "$^2$",
        '\u{00b3}' => "$^3$",
        '\u{00bd}' => "$\\frac12$",
        '\u{2013}' => "--",
        '\u{2014}' => "---",
        '\u{2026}' => "\\ldots{}",
        '\u{2018}' => "`",
        '\u{2019}' => "'",
        '\u{201c}' => "``",
        '\u{201d}' => "''",
        '\u{00df}' => "\\ss{}",
        '\u{00e6}' => "\\ae{}",
        '\u{00c6}' => "\\AE{}",
        '\u{00f8}' => "\\o{}",
        '\u{00d8}' => "\\O{}",
        '\u{00e5}' => "\\aa{}",
        '\u{00c5}' => "\\AA{}",
        '\u{2020}' => "\\dag{}",
        '\u{03b1}'..='\u{03c9}' => return greek(c),
        _ => return accented(c).unwrap_or_else(|| "?".into()),
    };
    s.to_string()
}

fn greek(c: char) -> String {
    const NAMES: [&str; 25] = [
        "alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota", "kappa",
        "lambda", "mu", "nu", "xi", "o", "pi", "rho", "varsigma", "sigma", "tau", "upsilon", "phi",
        "chi", "psi", "omega",
    ];
    let name = NAMES[(c as u32 - 0x03b1) as usize];
    if name == "o" {
        "o".into()
    } else {
        format!("$\\{name}$")
    }
}

/// Latin-1 letters with an accent as `\'{e}` and the like.
fn accented(c: char) -> Option<String> {
    let (accent, base) = match c {
        'À'..='Å'
        | 'à'..='å'
        | 'È'..='Ë'
        | 'è'..='ë'
        | 'Ì'..='Ï'
        | 'ì'..='ï'
        | 'Ò'..='Ö'
        | 'ò'..='ö'
        | 'Ù'..='Ü'
        | 'ù'..='ü'
        | 'Ñ'
        | 'ñ'
        | 'Ý'
        | 'ý'
        | 'ÿ'
        | 'Ç'
        | 'ç' => {
            let lower = c.to_lowercase().next()?;
            let base_of = |b: char| {
                if c.is_uppercase() {
                    b.to_ascii_uppercase()
                } else {
                    b
                }
            };
            let (accent, b) = match lower {
                'à' | 'è' | 'ì' | 'ò' | 'ù' => ("`", lower_base(lower)),
                'á' | 'é' | 'í' | 'ó' | 'ú' | 'ý' => ("'", lower_base(lower)),
                'â' | 'ê' | 'î' | 'ô' | 'û' => ("^", lower_base(lower)),
                'ã' | 'õ' | 'ñ' => ("~", lower_base(lower)),
                'ä' | 'ë' | 'ï' | 'ö' | 'ü' | 'ÿ' => ("\"", lower_base(lower)),
                'ç' => ("c", 'c'),
                _ => return None,
            };
            (accent, base_of(b))
        }
        _ => return None,
    };
    let base = match base {
        'i' => "\\i".to_string(),
        b => b.to_string(),
    };
    Some(if accent == "c" {
        format!("\\c{{{base}}}")
    } else {
        format!("\\{accent}{{{base}}}")
    })
}

fn lower_base(c: char) -> char {
    match c {
        'à' | 'á' | 'â' | 'ã' | 'ä' => 'a',
        'è' | 'é' | 'ê' | 'ë' => 'e',
        'ì' | 'í' | 'î' | 'ï' => 'i',
        'ò' | 'ó' | 'ô' | 'õ' | 'ö' => 'o',
        'ù' | 'ú' | 'û' | 'ü' => 'u',
        'ý' | 'ÿ' => 'y',
        'ñ' => 'n',
        _ => c,
    }
}

/// `s` escaped for a GitHub Markdown table cell: the pipe, backslash and inline markup are
/// backslash-escaped, `<`, `>` and `&` written as entities, line breaks as spaces.
pub fn escape_markdown(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        match c {
            '|' | '\\' | '*' | '_' | '`' | '[' | ']' | '#' | '~' | '$' => {
                out.push('\\');
                out.push(c);
            }
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '&' => out.push_str("&amp;"),
            c if c.is_control() => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// How a column is aligned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Align {
    /// Text.
    Left,
    /// Numbers.
    Right,
}

/// A table in neither syntax: a caption line (the scene's title), a header, body rows in
/// blocks separated by rules, and notes under it. Every string is plain text; the writers
/// escape it.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Column headings and alignment.
    pub columns: Vec<(String, Align)>,
    /// Blocks of rows: each block may start with a heading row spanning the table (a
    /// scene's title in the summary), then its rows of cells.
    pub blocks: Vec<Block>,
    /// Lines under the table (what the marks mean).
    pub notes: Vec<String>,
}

/// A block of a [`Grid`].
#[derive(Debug, Clone, PartialEq)]
pub struct Block {
    /// A heading over the block (spans every column), if any.
    pub heading: Option<String>,
    /// Rows, one cell per column.
    pub rows: Vec<Vec<String>>,
}

impl Grid {
    /// The table as a booktabs `tabular` (needs `\usepackage{booktabs}`).
    pub fn to_latex(&self) -> String {
        let n = self.columns.len();
        let spec: String = self
            .columns
            .iter()
            .map(|(_, a)| if *a == Align::Left { 'l' } else { 'r' })
            .collect();
        let mut out = format!("\\begin{{tabular}}{{{spec}}}\n\\toprule\n");
        let head: Vec<String> = self.columns.iter().map(|(h, _)| escape(h)).collect();
        out.push_str(&head.join(" & "));
        out.push_str(" \\\\\n");
        for b in &self.blocks {
            out.push_str("\\midrule\n");
            if let Some(h) = &b.heading {
                out.push_str(&format!(
                    "\\multicolumn{{{n}}}{{l}}{{\\textbf{{{}}}}} \\\\\n",
                    escape(h)
                ));
            }
            for r in &b.rows {
                let cells: Vec<String> = r.iter().map(|c| latex_cell(c)).collect();
                out.push_str(&cells.join(" & "));
                out.push_str(" \\\\\n");
            }
        }
        out.push_str("\\bottomrule\n");
        for note in &self.notes {
            out.push_str(&format!(
                "\\multicolumn{{{n}}}{{l}}{{\\footnotesize {}}} \\\\\n",
                escape(note)
            ));
        }
        out.push_str("\\end{tabular}\n");
        out
    }

    /// The table in GitHub Markdown (block headings as bold rows, notes as lines under it).
    pub fn to_markdown(&self) -> String {
        let n = self.columns.len();
        let mut out = String::new();
        let head: Vec<String> = self
            .columns
            .iter()
            .map(|(h, _)| escape_markdown(h))
            .collect();
        out.push_str(&format!("| {} |\n", head.join(" | ")));
        let rule: Vec<&str> = self
            .columns
            .iter()
            .map(|(_, a)| if *a == Align::Left { ":---" } else { "---:" })
            .collect();
        out.push_str(&format!("|{}|\n", rule.join("|")));
        for b in &self.blocks {
            if let Some(h) = &b.heading {
                let mut cells = vec![format!("**{}**", escape_markdown(h))];
                cells.resize(n, String::new());
                out.push_str(&format!("| {} |\n", cells.join(" | ")));
            }
            for r in &b.rows {
                let cells: Vec<String> = r.iter().map(|c| markdown_cell(c)).collect();
                out.push_str(&format!("| {} |\n", cells.join(" | ")));
            }
        }
        for note in &self.notes {
            out.push_str(&format!("\n{}\n", escape_markdown(note)));
        }
        out
    }
}

/// The significance mark a cell may end with (a plain `*` in the grid).
pub const MARK: char = '*';

/// A cell in LaTeX: escaped, a trailing significance mark as a superscript.
fn latex_cell(c: &str) -> String {
    match c.strip_suffix(MARK) {
        Some(v) if !v.is_empty() => format!("{}\\textsuperscript{{*}}", escape(v)),
        _ => escape(c),
    }
}

/// A cell in Markdown: escaped, a trailing significance mark kept as a visible `*`.
fn markdown_cell(c: &str) -> String {
    match c.strip_suffix(MARK) {
        Some(v) if !v.is_empty() => format!("{}\\*", escape_markdown(v)),
        _ => escape_markdown(c),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_special_is_escaped() {
        assert_eq!(
            escape(r"a_b & 5% #1 $x {y} ~z ^w \q"),
            r"a\_b \& 5\% \#1 \$x \{y\} \textasciitilde{}z \textasciicircum{}w \textbackslash{}q"
        );
        assert_eq!(escape("<|>"), r"\textless{}\textbar{}\textgreater{}");
        assert_eq!(
            escape("\u{2212}1.5\u{a0}µs × 2"),
            r"$-$1.5~$\mu$s $\times$ 2"
        );
        assert_eq!(escape("Café Müller ç"), r#"Caf\'{e} M\"{u}ller \c{c}"#);
        assert_eq!(escape("naïve"), r#"na\"{\i}ve"#);
        assert_eq!(escape("a\nb"), "a b");
        assert_eq!(escape("漢"), "?");
        assert_eq!(escape("α–ω"), r"$\alpha$--$\omega$");
    }

    #[test]
    fn markdown_cells_cannot_break_the_table() {
        assert_eq!(escape_markdown("a|b_c*<d>&"), r"a\|b\_c\*&lt;d&gt;&amp;");
        assert_eq!(escape_markdown("x\ny"), "x y");
    }

    fn grid() -> Grid {
        Grid {
            columns: vec![
                ("Planner".into(), Align::Left),
                ("Time".into(), Align::Right),
            ],
            blocks: vec![Block {
                heading: Some("A_B & C".into()),
                rows: vec![
                    vec!["rrt".into(), "1.0".into()],
                    vec!["improved".into(), "0.5*".into()],
                ],
            }],
            notes: vec!["* p < 0.05".into()],
        }
    }

    #[test]
    fn latex_and_markdown_of_a_grid() {
        let tex = grid().to_latex();
        assert!(tex.starts_with("\\begin{tabular}{lr}\n\\toprule\nPlanner & Time \\\\\n"));
        assert!(tex.contains("\\multicolumn{2}{l}{\\textbf{A\\_B \\& C}} \\\\\n"));
        assert!(tex.contains("improved & 0.5\\textsuperscript{*} \\\\\n"));
        assert!(tex.contains("\\bottomrule\n"));
        assert!(tex.ends_with("\\end{tabular}\n"));
        let md = grid().to_markdown();
        assert!(md.starts_with("| Planner | Time |\n|:---|---:|\n| **A\\_B &amp; C** |  |\n"));
        assert!(md.contains("| improved | 0.5\\* |\n"));
    }
}
