//! `#[derive(Variables)]`: the FMI variables of a struct, declared once, on its fields.
//!
//! ```ignore
//! #[derive(Variables)]
//! struct Outputs {
//!     #[fmi(output, name = "leg[{leg}].foot.force", index(leg = LEG_LABELS), unit = "N",
//!           description = "normal force on the sole of leg {leg}")]
//!     force: [f64; 6],
//! }
//! ```
//!
//! Each `#[fmi(...)]` attribute on a field declares one variable, or one per element of the
//! index space given by `index(...)`; a field may carry several attributes (one per sub-field
//! reached by `path = ...`). The variables get their value references in declaration order.
//! Keys:
//!
//! * causality: `input`, `output`, `parameter` (fixed), `tunable` (a tunable parameter),
//!   `calculated_parameter`, `local`; or `flatten` (the field's type derives `Variables`
//!   itself and its variables are declared here, in order);
//! * `name = "..."`, `description = "..."`: templates in which `{key}` is replaced by the
//!   label of index `key` (of this field or of an enclosing flattened field);
//! * `index(key = LABELS, ...)`: the field is indexed `[key]...` in that order, over
//!   `0..LABELS.len()`; `LABELS[i]` is the label. The index variables (`usize`) are in scope
//!   in `min`, `max`;
//! * `path = a.b`: the variable is the field's sub-field `a.b` (before the indices);
//! * `unit = "..."`, `min = expr`, `max = expr` (checked by the layer at every set);
//! * `check = path`: `fn(&T) -> Result<(), String>`, a further check at set;
//! * `with = Codec`: the conversion between the field's type and the FMI type, a type
//!   implementing `fmi2_export::Codec<T>` (default `fmi2_export::Plain` for `Scalar`s);
//! * `group = "..."`: consecutive fields with the same group are expanded together, element
//!   by element of their common leading indices (`angle`, `rate` of each joint in turn).

use proc_macro::TokenStream;
use proc_macro2::TokenStream as Tokens;
use quote::quote;
use syn::{Data, DeriveInput, Expr, Fields, Ident, LitStr, Path, parse_macro_input, spanned::Spanned};

#[proc_macro_derive(Variables, attributes(fmi))]
pub fn derive_variables(input: TokenStream) -> TokenStream {
    let input = parse_macro_input!(input as DeriveInput);
    match expand(&input) {
        Ok(t) => t.into(),
        Err(e) => e.to_compile_error().into(),
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Input,
    Output,
    Parameter,
    Tunable,
    CalculatedParameter,
    Local,
    Flatten,
}

/// One `#[fmi(...)]` attribute.
struct Decl {
    field: Ident,
    kind: Kind,
    name: Option<LitStr>,
    description: Option<LitStr>,
    unit: Option<LitStr>,
    min: Option<Expr>,
    max: Option<Expr>,
    check: Option<Path>,
    with: Option<Path>,
    path: Option<Expr>,
    index: Vec<(Ident, Expr)>,
    group: Option<String>,
    span: proc_macro2::Span,
}

fn parse_decl(field: &Ident, attr: &syn::Attribute) -> syn::Result<Decl> {
    let mut kind = None;
    let mut d = Decl {
        field: field.clone(),
        kind: Kind::Local,
        name: None,
        description: None,
        unit: None,
        min: None,
        max: None,
        check: None,
        with: None,
        path: None,
        index: Vec::new(),
        group: None,
        span: attr.span(),
    };
    attr.parse_nested_meta(|meta| {
        let key = meta.path.get_ident().map(|i| i.to_string()).unwrap_or_default();
        let mut set_kind = |k| {
            if kind.replace(k).is_some() {
                return Err(meta.error("more than one causality"));
            }
            Ok(())
        };
        match key.as_str() {
            "input" => set_kind(Kind::Input),
            "output" => set_kind(Kind::Output),
            "parameter" => set_kind(Kind::Parameter),
            "tunable" => set_kind(Kind::Tunable),
            "calculated_parameter" => set_kind(Kind::CalculatedParameter),
            "local" => set_kind(Kind::Local),
            "flatten" => set_kind(Kind::Flatten),
            "name" => {
                d.name = Some(meta.value()?.parse()?);
                Ok(())
            }
            "description" => {
                d.description = Some(meta.value()?.parse()?);
                Ok(())
            }
            "unit" => {
                d.unit = Some(meta.value()?.parse()?);
                Ok(())
            }
            "min" => {
                d.min = Some(meta.value()?.parse()?);
                Ok(())
            }
            "max" => {
                d.max = Some(meta.value()?.parse()?);
                Ok(())
            }
            "check" => {
                d.check = Some(meta.value()?.parse()?);
                Ok(())
            }
            "with" => {
                d.with = Some(meta.value()?.parse()?);
                Ok(())
            }
            "path" => {
                d.path = Some(meta.value()?.parse()?);
                Ok(())
            }
            "group" => {
                let g: LitStr = meta.value()?.parse()?;
                d.group = Some(g.value());
                Ok(())
            }
            "index" => meta.parse_nested_meta(|m| {
                let key = m.path.get_ident().cloned().ok_or_else(|| m.error("an index is named by one identifier"))?;
                d.index.push((key, m.value()?.parse()?));
                Ok(())
            }),
            _ => Err(meta.error(format!("unknown key `{key}` of #[fmi(...)]"))),
        }
    })?;
    d.kind = kind.ok_or_else(|| {
        syn::Error::new(d.span, "#[fmi(...)] needs a causality (input, output, parameter, ...) or flatten")
    })?;
    if d.kind != Kind::Flatten && d.name.is_none() {
        return Err(syn::Error::new(d.span, "#[fmi(...)] needs name = \"...\""));
    }
    if d.kind == Kind::Flatten && (d.name.is_some() || !d.index.is_empty() || d.path.is_some()) {
        return Err(syn::Error::new(d.span, "flatten takes no name, index or path"));
    }
    Ok(d)
}

fn expand(input: &DeriveInput) -> syn::Result<Tokens> {
    let ty = &input.ident;
    let Data::Struct(data) = &input.data else {
        return Err(syn::Error::new(input.span(), "#[derive(Variables)] is for structs"));
    };
    let Fields::Named(fields) = &data.fields else {
        return Err(syn::Error::new(input.span(), "#[derive(Variables)] needs named fields"));
    };
    let mut decls = Vec::new();
    for f in &fields.named {
        let ident = f.ident.as_ref().expect("named field");
        for attr in f.attrs.iter().filter(|a| a.path().is_ident("fmi")) {
            decls.push(parse_decl(ident, attr)?);
        }
    }
    // Units of expansion: a declaration alone, or a run of consecutive ones of the same group.
    let mut units: Vec<Vec<Decl>> = Vec::new();
    for d in decls {
        match units.last_mut() {
            Some(u) if d.group.is_some() && u[0].group == d.group => u.push(d),
            _ => units.push(vec![d]),
        }
    }
    let body = units.iter().map(|u| unit(ty, u)).collect::<syn::Result<Vec<_>>>()?;
    let (impl_generics, ty_generics, where_clause) = input.generics.split_for_impl();
    Ok(quote! {
        impl #impl_generics ::fmi2_export::Variables for #ty #ty_generics #where_clause {
            fn declare<__M: 'static>(
                __t: &mut ::fmi2_export::VariableTable<__M>,
                __at: &::fmi2_export::At<__M, Self>,
                __labels: &::fmi2_export::Labels,
            ) {
                #(#body)*
            }
        }
    })
}

/// The leading indices all declarations of a group share.
fn shared_indices(u: &[Decl]) -> syn::Result<Vec<(Ident, Expr)>> {
    let mut shared = u[0].index.clone();
    for d in &u[1..] {
        let n = shared.iter().zip(&d.index).take_while(|(a, b)| a.0 == b.0).count();
        shared.truncate(n);
    }
    if u.len() > 1 && shared.is_empty() {
        return Err(syn::Error::new(u[0].span, "the fields of a group share no leading index"));
    }
    Ok(shared)
}

fn loops(indices: &[(Ident, Expr)], inner: Tokens) -> Tokens {
    indices.iter().rev().fold(inner, |acc, (key, labels)| {
        let k = key.to_string();
        quote! {
            for #key in 0..(#labels).len() {
                let __labels = &__labels.with(#k, (#labels)[#key]);
                #acc
            }
        }
    })
}

fn unit(ty: &Ident, u: &[Decl]) -> syn::Result<Tokens> {
    let shared = shared_indices(u)?;
    let members = u
        .iter()
        .map(|d| {
            let own = &d.index[shared.len()..];
            Ok(loops(own, declaration(ty, d)?))
        })
        .collect::<syn::Result<Vec<_>>>()?;
    Ok(loops(&shared, quote! { #(#members)* }))
}

fn declaration(ty: &Ident, d: &Decl) -> syn::Result<Tokens> {
    let field = &d.field;
    if d.kind == Kind::Flatten {
        return Ok(quote! {
            ::fmi2_export::Variables::declare(
                __t,
                &__at.then(|__s: &#ty| &__s.#field, |__s: &mut #ty| &mut __s.#field),
                __labels,
            );
        });
    }
    let path = d.path.as_ref().map(|p| quote! { .#p });
    let idx = d.index.iter().map(|(k, _)| quote! { [#k] });
    let idx2 = idx.clone();
    let access = quote! { __s.#field #path #(#idx)* };
    let access_mut = quote! { __s.#field #path #(#idx2)* };
    let causality = match d.kind {
        Kind::Input => quote! { Input },
        Kind::Output => quote! { Output },
        Kind::Parameter | Kind::Tunable => quote! { Parameter },
        Kind::CalculatedParameter => quote! { CalculatedParameter },
        Kind::Local => quote! { Local },
        Kind::Flatten => unreachable!(),
    };
    let tunable = d.kind == Kind::Tunable;
    let settable = matches!(d.kind, Kind::Input | Kind::Parameter | Kind::Tunable);
    let name = d.name.as_ref().expect("checked");
    let description = d.description.as_ref().map_or_else(|| quote! { "" }, |s| quote! { #s });
    let unit = d.unit.as_ref().map_or_else(|| quote! { None }, |s| quote! { Some(#s) });
    let min = d.min.as_ref().map_or_else(|| quote! { None }, |e| quote! { Some((#e) as f64) });
    let max = d.max.as_ref().map_or_else(|| quote! { None }, |e| quote! { Some((#e) as f64) });
    let check = d.check.as_ref().map_or_else(|| quote! { None }, |p| quote! { Some(#p) });
    let codec = d.with.as_ref().map_or_else(|| quote! { ::fmi2_export::Plain }, |p| quote! { #p });
    Ok(quote! {
        __t.declare_field::<_, #codec>(
            __at.then(move |__s: &#ty| &#access, move |__s: &mut #ty| &mut #access_mut),
            ::fmi2_export::FieldDecl {
                name: __labels.expand(#name),
                description: __labels.expand(#description),
                causality: ::fmi2_export::Causality::#causality,
                tunable: #tunable,
                settable: #settable,
                unit: #unit,
                min: #min,
                max: #max,
                check: #check,
            },
        );
    })
}
