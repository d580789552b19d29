//! Conversions between Python arguments (numpy arrays, array-likes, leg names) and the core's
//! types. Every array argument goes through [`read_batch`], every array result through
//! [`to_numpy`], every dict of settings through [`from_py`] (the serde types of the TOML
//! files), so shapes, dtypes, field names and messages are the same everywhere.

use crate::errors::value_error;
use hexapod_core::{LegId, Matrix3, PerLeg, Vector3};
use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{
    AllowTypeChange, IntoPyArray, PyArrayDescrMethods, PyArrayDyn, PyArrayLikeDyn, PyUntypedArray,
    PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use serde::Serialize;
use serde::de::DeserializeOwned;

/// One 3-vector per item: `(3,)` or `(N, 3)`.
pub const VEC3: &[&[usize]] = &[&[3]];
/// Six 3-vectors (or 18 numbers, leg-major) per item: `(6, 3)`, `(18,)`, `(N, 6, 3)` or
/// `(N, 18)`.
pub const PER_LEG_VEC3: &[&[usize]] = &[&[6, 3], &[18]];

/// The numbers of an array argument: one item, or a batch of N items along a leading axis.
#[derive(Debug)]
pub struct Batch {
    /// The values in C order, `item_len` per item.
    data: Vec<f64>,
    /// Numbers per item.
    item_len: usize,
    /// `None` for a single item, `Some(n)` for a batch of n items.
    pub count: Option<usize>,
}

impl Batch {
    /// The items as fixed-size arrays (one for a single item).
    pub fn items<const K: usize>(&self) -> impl Iterator<Item = [f64; K]> + '_ {
        debug_assert_eq!(K, self.item_len);
        self.data.chunks_exact(K).map(|c| {
            let mut a = [0.0; K];
            a.copy_from_slice(c);
            a
        })
    }

    /// The items as slices of `item_len` numbers.
    pub fn rows(&self) -> impl Iterator<Item = &[f64]> + '_ {
        self.data.chunks_exact(self.item_len)
    }

    /// Item `index` as an array.
    pub fn item<const K: usize>(&self, index: usize) -> [f64; K] {
        let mut a = [0.0; K];
        a.copy_from_slice(&self.data[index * K..(index + 1) * K]);
        a
    }

    /// The index of an item as the user sees it: `Some(row)` in a batch, `None` otherwise.
    pub fn user_index(&self, index: usize) -> Option<usize> {
        self.count.map(|_| index)
    }

    /// A `ValueError` naming the first item with a NaN or infinite value, if any.
    pub fn require_finite(&self, name: &str) -> PyResult<()> {
        match self.data.iter().position(|v| !v.is_finite()) {
            None => Ok(()),
            Some(k) => {
                let i = k / self.item_len;
                let item = &self.data[i * self.item_len..(i + 1) * self.item_len];
                let at = self.count.map(|_| format!("[{i}]")).unwrap_or_default();
                Err(value_error(format!("{name}{at} = {item:?} is not finite")))
            }
        }
    }
}

fn shape_text(shape: &[usize], batched: bool) -> String {
    let mut parts: Vec<String> = shape.iter().map(usize::to_string).collect();
    if batched {
        parts.insert(0, "N".to_owned());
    }
    match parts.len() {
        1 => format!("({},)", parts[0]),
        _ => format!("({})", parts.join(", ")),
    }
}

/// Reads array argument `name` of any shape (a numpy array, a number, or anything
/// `numpy.asarray` turns into real numbers) as float64.
///
/// # Errors
/// `TypeError` for non-real data (complex or bool arrays, objects numpy cannot convert);
/// `ValueError` for data numpy rejects as values (ragged lists, unparsable strings).
pub fn read_array(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<ArrayD<f64>> {
    if let Ok(array) = obj.cast::<PyUntypedArray>() {
        let kind = array.dtype().kind();
        if !matches!(kind, b'f' | b'i' | b'u') {
            return Err(PyTypeError::new_err(format!(
                "{name}: expected real numbers, got an array of dtype {}",
                array.dtype()
            )));
        }
    } else if obj.is_instance_of::<PyBool>() {
        return Err(PyTypeError::new_err(format!(
            "{name}: expected real numbers, got a bool"
        )));
    }
    let array = obj
        .extract::<PyArrayLikeDyn<'_, f64, AllowTypeChange>>()
        .map_err(|e| {
            // numpy's ValueErrors (ragged nesting, unparsable strings) stay ValueErrors.
            let message = format!(
                "{name}: expected an array of real numbers ({})",
                e.value(obj.py())
            );
            if e.is_instance_of::<PyValueError>(obj.py()) {
                value_error(message)
            } else {
                PyTypeError::new_err(message)
            }
        })?;
    // A broadcast view (numpy.broadcast_to) claims any size for free; copying it must not
    // abort the interpreter on a failed allocation.
    let n = array.as_array().len();
    if n > MAX_ARRAY_ELEMENTS {
        return Err(value_error(format!(
            "{name}: {n} numbers is more than the limit of {MAX_ARRAY_ELEMENTS} per argument"
        )));
    }
    Ok(array.as_array().to_owned())
}

/// The most numbers one array argument may hold (2^27, 1 GiB of float64).
pub const MAX_ARRAY_ELEMENTS: usize = 1 << 27;

/// Reads array argument `name` (a numpy array or anything `numpy.asarray` turns into real
/// numbers) whose shape must be one of `forms`, or one of them with a leading batch axis.
///
/// # Errors
/// `TypeError` for non-real data (complex or bool arrays, objects numpy cannot convert);
/// `ValueError` for data numpy rejects as values (ragged lists, unparsable strings) and for
/// any other shape, naming the accepted ones.
pub fn read_batch(obj: &Bound<'_, PyAny>, name: &str, forms: &[&[usize]]) -> PyResult<Batch> {
    let array = read_array(obj, name)?;
    let shape = array.shape();
    let count = forms.iter().find_map(|form| {
        if shape == *form {
            Some((None, form))
        } else if shape.len() == form.len() + 1 && shape[1..] == **form {
            Some((Some(shape[0]), form))
        } else {
            None
        }
    });
    let Some((count, form)) = count else {
        let accepted: Vec<String> = forms
            .iter()
            .map(|f| shape_text(f, false))
            .chain(forms.iter().map(|f| shape_text(f, true)))
            .collect();
        let (last, first) = accepted.split_last().expect("forms is never empty");
        return Err(value_error(format!(
            "{name}: expected shape {} or {last}, got {}",
            first.join(", "),
            shape_text(shape, false)
        )));
    };
    Ok(Batch {
        data: array.iter().copied().collect(),
        item_len: form.iter().product(),
        count,
    })
}

/// A float64 array of shape `item_shape`, or `(n, *item_shape)` for a batch of `n`, from
/// `data` in C order.
pub fn to_numpy<'py>(
    py: Python<'py>,
    data: Vec<f64>,
    count: Option<usize>,
    item_shape: &[usize],
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let shape: Vec<usize> = count
        .into_iter()
        .chain(item_shape.iter().copied())
        .collect();
    let array = ArrayD::from_shape_vec(IxDyn(&shape), data)
        .map_err(|e| value_error(format!("internal shape error: {e}")))?;
    Ok(array.into_pyarray(py))
}

/// A `(6, K)` array with row `leg` equal to `f(leg)`.
pub fn per_leg<'py, const K: usize>(
    py: Python<'py>,
    f: impl Fn(LegId) -> [f64; K],
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let data = LegId::ALL.into_iter().flat_map(f).collect();
    to_numpy(py, data, Some(6), &[K])
}

/// The entries of a 3×3 matrix in row-major (C) order, as numpy lays them out.
pub fn matrix_rows(m: &Matrix3<f64>) -> [f64; 9] {
    std::array::from_fn(|k| m[(k / 3, k % 3)])
}

/// The six body-frame vectors of an 18-number item (leg-major).
pub fn per_leg_vectors(item: &[f64; 18]) -> PerLeg<Vector3<f64>> {
    PerLeg::from_fn(|leg| {
        let i = 3 * leg.index();
        Vector3::new(item[i], item[i + 1], item[i + 2])
    })
}

/// The leg named by `obj`: a name (`"lf"`, ..., `"rr"`, any case) or an integer index
/// 0..5.
/// Used as `#[pyo3(from_py_with = convert::leg)]`.
///
/// # Errors
/// `ValueError` for an unknown name or index, `TypeError` for anything else.
pub fn leg(obj: &Bound<'_, PyAny>) -> PyResult<LegId> {
    if let Ok(name) = obj.cast::<PyString>() {
        let name = name.to_cow()?;
        return name
            .parse::<LegId>()
            .map_err(|e| value_error(format!("leg {name:?}: {e}")));
    }
    // Integers: Python's and numpy's (anything with `__index__`), but not bools.
    if obj.hasattr(intern!(obj.py(), "__index__"))? && !obj.is_instance_of::<PyBool>() {
        let index: i64 = obj.extract()?;
        return usize::try_from(index)
            .ok()
            .and_then(LegId::from_index)
            .ok_or_else(|| value_error(format!("leg index {index}: expected 0..5")));
    }
    Err(PyTypeError::new_err(format!(
        "leg: expected a name (lf, lm, lr, rf, rm, rr) or an index 0..5, got {}",
        obj.get_type().name()?
    )))
}

/// The error policy of batched inverse kinematics (`errors=` argument).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OnError {
    /// Raise the first failure (in item order, then leg order).
    Raise,
    /// Fill the joints of each failing foot with NaN and go on.
    Nan,
}

impl OnError {
    /// Parses `"raise"` or `"nan"`.
    ///
    /// # Errors
    /// `ValueError` for anything else.
    pub fn parse(s: &str) -> PyResult<OnError> {
        match s {
            "raise" => Ok(OnError::Raise),
            "nan" => Ok(OnError::Nan),
            other => Err(value_error(format!(
                "errors={other:?}: expected \"raise\" or \"nan\""
            ))),
        }
    }
}

/// What [`toml_value_with`] found wrong, for the caller to turn into its exception.
pub enum TomlProblem {
    /// A dict key that is not a str (`TypeError` by default).
    Key(String),
    /// An int outside 64 bits (`ValueError` by default).
    Range(String),
    /// A value TOML cannot hold: None, an object (`TypeError` by default).
    Type(String),
}

/// A Python value as a TOML value, the form every config type's serde `Deserialize` reads
/// (the same as in a TOML file): dicts with str keys, lists and tuples, str, bool, int,
/// float, `os.PathLike`, numpy scalars and arrays (via `tolist()`). `field` is the dotted
/// path of `obj` ("" at the top), for the errors.
///
/// # Errors
/// `TypeError` naming the field for a non-str key or a value TOML cannot hold (None, an
/// object), `ValueError` for an int outside 64 bits.
pub fn toml_value(obj: &Bound<'_, PyAny>, field: &str) -> PyResult<toml::Value> {
    toml_value_with(obj, field, &|field, problem| match problem {
        TomlProblem::Key(what) | TomlProblem::Type(what) => {
            PyTypeError::new_err(format!("{field}: {what}"))
        }
        TomlProblem::Range(what) => value_error(format!("{field}: {what}")),
    })
}

/// [`toml_value`] with the caller's exceptions: `bad(field, problem)`.
///
/// # Errors
/// What `bad` makes of the first problem, or the error of a failing Python call.
pub fn toml_value_with(
    obj: &Bound<'_, PyAny>,
    field: &str,
    bad: &dyn Fn(&str, TomlProblem) -> PyErr,
) -> PyResult<toml::Value> {
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut table = toml::Table::new();
        for (key, value) in d.iter() {
            let Ok(key) = key.extract::<String>() else {
                return Err(bad(
                    field,
                    TomlProblem::Key(format!("key {key} is not a str")),
                ));
            };
            let path = if field.is_empty() {
                key.clone()
            } else {
                format!("{field}.{key}")
            };
            table.insert(key, toml_value_with(&value, &path, bad)?);
        }
        return Ok(toml::Value::Table(table));
    }
    if obj.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(obj.is_truthy()?));
    }
    if obj.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(obj.extract()?));
    }
    if obj.is_instance_of::<PyInt>() {
        return obj.extract::<i64>().map(toml::Value::Integer).map_err(|_| {
            bad(
                field,
                TomlProblem::Range(format!("{obj} does not fit a 64-bit integer")),
            )
        });
    }
    if obj.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(obj.extract()?));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let items = obj
            .try_iter()?
            .enumerate()
            .map(|(k, item)| toml_value_with(&item?, &format!("{field}[{k}]"), bad))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(toml::Value::Array(items));
    }
    if obj.hasattr(intern!(obj.py(), "__fspath__"))? {
        let path: std::path::PathBuf = obj.extract()?;
        return Ok(toml::Value::String(path.display().to_string()));
    }
    // numpy scalars and arrays.
    if obj.hasattr(intern!(obj.py(), "tolist"))? {
        let plain = obj.call_method0(intern!(obj.py(), "tolist"))?;
        if !plain.is(obj) {
            return toml_value_with(&plain, field, bad);
        }
    }
    let what = if obj.is_none() {
        "None has no value here (leave the key out)".to_owned()
    } else {
        format!(
            "expected a number, str, bool, list or dict, got {}",
            obj.get_type().name()?
        )
    };
    Err(bad(field, TomlProblem::Type(what)))
}

/// `obj` (a dict of settings, a name, ...) as the Rust type `T`, read by `T`'s serde
/// `Deserialize`, the same as `T` in a TOML file, so unknown keys are refused where the TOML
/// type refuses them. `name` is what the user called it (e.g. `touchdown`).
///
/// # Errors
/// `TypeError` for a value TOML cannot hold; `ValueError` for anything `T` rejects (an
/// unknown key, a wrong type, a missing field, an unknown name), naming the dotted field,
/// e.g. `touchdown.search_speed: invalid type: string "fast", expected f64`.
pub fn from_py<T: DeserializeOwned>(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<T> {
    from_toml(toml_value(obj, name)?, name)
}

/// `value` as the Rust type `T` by its serde `Deserialize`; see [`from_py`].
///
/// # Errors
/// `ValueError` naming the dotted field under `name`.
pub fn from_toml<T: DeserializeOwned>(value: toml::Value, name: &str) -> PyResult<T> {
    value.try_into().map_err(|e: toml::de::Error| {
        // Without source text, the parser names the field in a trailing ``in `a.b` `` line.
        let text = e.to_string();
        let text = text.trim_end();
        let (message, path) = match text.rsplit_once('\n') {
            Some((m, last)) => match last.strip_prefix("in `").and_then(|l| l.strip_suffix('`')) {
                Some(path) => (m.trim_end(), Some(path)),
                None => (text, None),
            },
            None => (text, None),
        };
        match path {
            Some(path) => value_error(format!("{name}.{path}: {message}")),
            None => value_error(format!("{name}: {message}")),
        }
    })
}

/// The serde spelling of a unit enum variant (e.g. `height_only`), as [`from_py`] reads it.
pub fn serde_name<T: Serialize>(value: &T) -> String {
    match toml::Value::try_from(value) {
        Ok(toml::Value::String(s)) => s,
        _ => String::new(),
    }
}

/// `value` as a Python object through its serde `Serialize` (the TOML data model): tables
/// become dicts, arrays lists, numbers int or float (NaN and infinities kept).
///
/// # Errors
/// `InternalError` if `T` has no TOML form (a bug: e.g. a `None` at the top).
pub fn to_py<'py, T: Serialize>(py: Python<'py>, value: &T) -> PyResult<Bound<'py, PyAny>> {
    let value = toml::Value::try_from(value)
        .map_err(|e| crate::errors::internal_error(py, &format!("serialization: {e}")))?;
    toml_to_py(py, &value)
}

fn toml_to_py<'py>(py: Python<'py>, value: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match value {
        toml::Value::String(s) => s.into_pyobject(py)?.into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(f) => f.into_pyobject(py)?.into_any(),
        toml::Value::Boolean(b) => b.into_pyobject(py)?.to_owned().into_any(),
        toml::Value::Datetime(d) => d.to_string().into_pyobject(py)?.into_any(),
        toml::Value::Array(items) => {
            let items = items
                .iter()
                .map(|v| toml_to_py(py, v))
                .collect::<PyResult<Vec<_>>>()?;
            PyList::new(py, items)?.into_any()
        }
        toml::Value::Table(table) => {
            let d = PyDict::new(py);
            for (k, v) in table {
                d.set_item(k, toml_to_py(py, v)?)?;
            }
            d.into_any()
        }
    })
}

/// Adds to the Python class `C` one read-only property per key of `fields(instance)` (the
/// serde form of the Rust struct `C` wraps, see [`to_py`]), taken from the dict of `sample`:
/// a field added to the Rust struct reaches Python without editing the bindings.
///
/// # Errors
/// A Python error from building the properties.
pub fn add_field_properties<C>(
    m: &Bound<'_, PyModule>,
    sample: &C,
    fields: for<'py> fn(&C, Python<'py>) -> PyResult<Bound<'py, PyDict>>,
) -> PyResult<()>
where
    C: pyo3::PyClass,
{
    let py = m.py();
    let class = py.get_type::<C>();
    let property = py.import("builtins")?.getattr("property")?;
    for key in fields(sample, py)?.keys() {
        let name: String = key.extract()?;
        let getter = pyo3::types::PyCFunction::new_closure(
            py,
            None,
            None,
            move |args: &Bound<'_, PyTuple>, _kwargs| -> PyResult<Py<PyAny>> {
                let slf = args.get_item(0)?;
                let slf = slf.cast::<C>()?;
                let dict = fields(&slf.borrow(), slf.py())?;
                dict.get_item(&name)?.map(Bound::unbind).ok_or_else(|| {
                    pyo3::exceptions::PyAttributeError::new_err(format!("no field {name}"))
                })
            },
        )?;
        class.setattr(key.extract::<String>()?, property.call1((getter,))?)?;
    }
    Ok(())
}
