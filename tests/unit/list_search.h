T(search_filters)
T(search_text)
T(search_visibility)
T(search_pages)
