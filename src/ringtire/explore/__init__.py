"""The design explorer (``ringtire explore``): a framework-free model of the app and its page on Bokeh's server."""
