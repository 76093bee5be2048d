//! The log categories an FMU declares in modelDescription.xml (the packager writes them, the
//! runtime filters its messages by them).

/// The log categories declared in modelDescription.xml, in declaration order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LogCategory {
    StatusWarning,
    StatusDiscard,
    StatusError,
    StatusFatal,
    Events,
    /// Not a message category of its own: enabling it enables every category.
    All,
}

impl LogCategory {
    /// Every category, in modelDescription order.
    pub const ALL: [LogCategory; 6] = [
        LogCategory::StatusWarning,
        LogCategory::StatusDiscard,
        LogCategory::StatusError,
        LogCategory::StatusFatal,
        LogCategory::Events,
        LogCategory::All,
    ];
    /// Name as declared in `<LogCategories>`.
    pub fn name(self) -> &'static str {
        match self {
            LogCategory::StatusWarning => "logStatusWarning",
            LogCategory::StatusDiscard => "logStatusDiscard",
            LogCategory::StatusError => "logStatusError",
            LogCategory::StatusFatal => "logStatusFatal",
            LogCategory::Events => "logEvents",
            LogCategory::All => "logAll",
        }
    }
    /// Description as declared in `<LogCategories>`.
    pub fn description(self) -> &'static str {
        match self {
            LogCategory::StatusWarning => "Calls that return fmi2Warning",
            LogCategory::StatusDiscard => "Calls that return fmi2Discard (a failed step)",
            LogCategory::StatusError => "Calls that return fmi2Error (misuse or a broken state)",
            LogCategory::StatusFatal => "Calls that return fmi2Fatal",
            LogCategory::Events => "Mode changes, communication steps, state save and restore",
            LogCategory::All => "Every category above",
        }
    }
    /// Look a category up by its declared name.
    pub fn from_name(name: &str) -> Option<LogCategory> {
        LogCategory::ALL.into_iter().find(|c| c.name() == name)
    }
    /// Position in [`LogCategory::ALL`] (the runtime's on/off table).
    pub fn index(self) -> usize {
        self as usize
    }
}
