//! CSV output of histories (with a header) and tables, written with the
//! `csv` crate. New tables should use [`write_table`] so that the CSV dialect
//! stays in one place (`writer`).
//!
//! The dialect is set explicitly rather than left to the crate's defaults:
//! `,` between fields, `\n` after each record, quotes only around fields
//! that need them (a comma, quote, `\n` or `\r`), quotes doubled inside,
//! records of any length. The crate also quotes an empty field that is a
//! whole record (`""`), so that a reader does not take it for a blank line.
//! Numbers are formatted here (`{:e}`), not by the crate. To change the
//! dialect, change `writer` and the fixtures that pin the bytes
//! (tests/fixtures.rs).

use crate::model::records::history::History;

/// The CSV writer with rpfc's dialect, into memory: a file is written in one
/// go once the whole text is known.
fn writer() -> csv::Writer<Vec<u8>> {
    csv::WriterBuilder::new()
        .delimiter(b',')
        .quote(b'"')
        .double_quote(true)
        .quote_style(csv::QuoteStyle::Necessary)
        .comment(None)
        .terminator(csv::Terminator::Any(b'\n'))
        // Table rows may differ in length from the header.
        .flexible(true)
        .from_writer(Vec::new())
}

/// Writes `records` with `writer` and returns the bytes.
fn to_bytes<R, I, F>(records: R) -> Result<Vec<u8>, String>
where
    R: IntoIterator<Item = I>,
    I: IntoIterator<Item = F>,
    F: AsRef<[u8]>,
{
    let mut w = writer();
    for r in records {
        w.write_record(r)
            .map_err(|e| format!("cannot format CSV: {e}"))?;
    }
    w.into_inner()
        .map_err(|e| format!("cannot format CSV: {}", e.error()))
}

/// Writes histories as columns: step, time, the `vs` history if given, then each history.
/// Rows are the steps sampled (by the `vs` history when given, else by any
/// history); a history with no sample at a step leaves a blank. With
/// `append`, rows are added to an existing file without a new header.
pub fn write_histories(
    path: &str,
    hs: &[&History],
    vs: Option<&History>,
    append: bool,
) -> Result<(), String> {
    let existing = append && std::path::Path::new(path).exists();
    let mut records: Vec<Vec<String>> = Vec::new();
    if !existing {
        let mut header = vec!["step".to_string(), "time".to_string()];
        header.extend(vs.iter().chain(hs).map(|h| h.name.clone()));
        records.push(header);
    }
    // The rows: (step, time) of the vs history, or the union over all.
    let mut rows: Vec<(u64, f64)> = match vs {
        Some(v) => v
            .steps
            .iter()
            .copied()
            .zip(v.times.iter().copied())
            .collect(),
        None => hs
            .iter()
            .flat_map(|h| h.steps.iter().copied().zip(h.times.iter().copied()))
            .collect(),
    };
    rows.sort_by_key(|r| r.0);
    rows.dedup_by_key(|r| r.0);
    // Each history's samples are in step order: walk them with a cursor.
    let mut cursors = vec![0usize; hs.len()];
    let mut vcur = 0usize;
    let value_at = |h: &History, c: &mut usize, step: u64| -> String {
        while *c < h.steps.len() && h.steps[*c] < step {
            *c += 1;
        }
        if *c < h.steps.len() && h.steps[*c] == step {
            format!("{:e}", h.values[*c])
        } else {
            String::new()
        }
    };
    for (step, time) in rows {
        let mut r = vec![step.to_string(), format!("{time:e}")];
        if let Some(v) = vs {
            r.push(value_at(v, &mut vcur, step));
        }
        for (h, c) in hs.iter().zip(cursors.iter_mut()) {
            r.push(value_at(h, c, step));
        }
        records.push(r);
    }
    let bytes = to_bytes(records)?;
    let res = if existing {
        use std::io::Write;
        std::fs::OpenOptions::new()
            .append(true)
            .open(path)
            .and_then(|mut f| f.write_all(&bytes))
    } else {
        std::fs::write(path, bytes)
    };
    res.map_err(|e| format!("cannot write the file: {e}"))
}

/// Writes a table with a header row.
pub fn write_table(
    path: &std::path::Path,
    header: &[String],
    rows: &[Vec<String>],
) -> Result<(), String> {
    let bytes = to_bytes(std::iter::once(header).chain(rows.iter().map(Vec::as_slice)))?;
    std::fs::write(path, bytes).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::records::history::HistSource;

    fn history(name: &str, steps: &[u64], values: &[f64]) -> History {
        History {
            name: name.to_string(),
            source: HistSource::Mech("time-total".into()),
            steps: steps.to_vec(),
            times: steps.iter().map(|&s| s as f64 * 0.5).collect(),
            values: values.to_vec(),
        }
    }

    #[test]
    fn names_with_a_comma_or_a_quote_are_quoted() {
        let dir = std::env::temp_dir().join(format!("rpfc-csv-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let a = history("p, \"x\"", &[1, 2], &[0.25, -3e-7]);
        let b = history("plain", &[2], &[1.0]);
        let file = dir.join("h.csv");
        let path = file.to_str().unwrap();
        write_histories(path, &[&a, &b], None, false).unwrap();
        let want = "step,time,\"p, \"\"x\"\"\",plain\n1,5e-1,2.5e-1,\n2,1e0,-3e-7,1e0\n";
        assert_eq!(std::fs::read_to_string(&file).unwrap(), want);
        // Appending adds rows only.
        write_histories(path, &[&a, &b], None, true).unwrap();
        let text = std::fs::read_to_string(&file).unwrap();
        assert_eq!(
            text,
            format!("{want}{}", &want[want.find('\n').unwrap() + 1..])
        );
        let t = dir.join("t.csv");
        let header = ["a,b".to_string(), "say \"hi\"".into(), "two\nlines".into()];
        write_table(&t, &header, &[vec!["1".into(), "".into(), "x".into()]]).unwrap();
        assert_eq!(
            std::fs::read_to_string(&t).unwrap(),
            "\"a,b\",\"say \"\"hi\"\"\",\"two\nlines\"\n1,,x\n"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
