# The belief from the whole history at once (when a knowledge base is opened): each link
# at its bin in the latest accepted perception that saw it. rules/belief.ru keeps the same
# belief up to date one perception at a time.
PREFIX ap: <http://artiplan.org/ontology#>
INSERT { ?link ap:believedBin ?bin ; ap:believedFrom ?p . }
WHERE {
    {
        SELECT ?link (MAX(?seq) AS ?last) WHERE {
            ?q a ap:AcceptedPerception ; ap:sequence ?seq ; ap:orientation ?o .
            ?o ap:ofLink ?link ; ap:bin [] .
        }
        GROUP BY ?link
    }
    ?p a ap:AcceptedPerception ; ap:sequence ?last ; ap:orientation ?o .
    ?o ap:ofLink ?link ; ap:bin ?bin .
}
